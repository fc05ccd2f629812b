% Draws only: the coefficient sets and weights of the released study script for seeds
% FIRST .. FIRST+N-1, in the order their script draws them after rand('twister', seed), without
% running their planners (seconds instead of minutes a field). Our own driver; its draws are
% checked against their script's own records (same seeds) by tools/compare_authors_waiting.
%   octave-cli --no-gui run draw_fields.m FIRST N OUT_DIR  ->  OUT_DIR/field_SEED.txt
args = argv();
first = str2double(args{1});
count = str2double(args{2});
out = args{3};
half_width = 10;
for seed = first:(first + count - 1)
  rand('twister', seed);
  % Their order: wait weight, move weight, number of peaks, then the initial and the final set
  % (centres before spreads, each a 2 x N_P block), then the field minimum.
  w_wait = 0.1 * rand;
  w_move = rand;
  n_p = 3 + round(37 * rand);
  ends = cell(1, 2);
  for e = 1:2
    centres = half_width * (2 * rand(2, n_p) - 1);
    spreads = 0.25 * half_width * (2 * rand(2, n_p) - 1);
    ends{e} = [ones(1, n_p); -centres; -spreads];
  end
  c_min = 0.1 * rand;
  f = fopen(fullfile(out, sprintf('field_%d.txt', seed)), 'w');
  fprintf(f, '# Draws of the released study script, Octave rand(''twister'', %d); no planner run.\n', seed);
  fprintf(f, 'seed %d\nn_peaks %d\nmin_assigned %.17g\nmax_assigned 1\n', seed, n_p, c_min);
  fprintf(f, 'wait_weight %.17g\nmove_weight %.17g\n', w_wait, w_move);
  fprintf(f, 'initial %.17g %.17g %.17g %.17g %.17g\n', ends{1});
  fprintf(f, 'final %.17g %.17g %.17g %.17g %.17g\n', ends{2});
  fclose(f);
end
