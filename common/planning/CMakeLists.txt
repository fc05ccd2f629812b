# ipas_planning: may include util/ and field/ only (not estimation/, its sibling on field).
add_library(ipas_planning STATIC
  assignment.cc
  graph_search.cc
  no_wait_graph.cc
  time_expanded.cc
  time_expanded_setup.cc
  time_expanded_pruning.cc
  time_expanded_dp.cc
  time_expanded_astar.cc
  time_expanded_durations.cc
  multires.cc
  multires_transform.cc
  multires_decomposition.cc
  multires_cell_graph.cc
)
add_library(ipas::planning ALIAS ipas_planning)
ipas_layer(ipas_planning)
# Threads: the time-expanded planners keep a thread_local workspace.
target_link_libraries(ipas_planning PUBLIC ipas_field PRIVATE Threads::Threads)
