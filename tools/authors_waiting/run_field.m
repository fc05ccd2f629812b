% Runs the authors' released Sec. 6.2.1 study script (one field per run, unchanged) with a fixed
% seed and exports what ipas needs to rebuild and plan the same field. Our own driver: the
% authors' code is read from their repository (see tools/compare_authors_waiting), not copied.
%   octave-cli --no-gui run_field.m SEED UNIFORM_DIR OUT_DIR
% Saves their record and sampled field to OUT_DIR/raw_SEED.mat, then export_field.m writes
% OUT_DIR/field_SEED.txt (the record ipas reads) and OUT_DIR/field_SEED.bin (every sampled field
% value, layer-major, vertex fastest, as doubles).
args = argv();
ipas_seed = str2double(args{1});
ipas_uniform = args{2};
ipas_out = args{3};
ipas_work = fullfile(ipas_out, sprintf('work_%d', ipas_seed));
mkdir(ipas_work);
addpath(ipas_uniform);
addpath(fileparts(mfilename('fullpath')));
cd(ipas_work);
save('-binary', fullfile(ipas_work, 'driver.bin'), 'ipas_seed', 'ipas_out', 'ipas_work');
rand('twister', ipas_seed);
% The script starts with `clear variables`; the generator state survives it, our variables do
% not, so they are reloaded afterwards.
sim_discrete_fullres_wait_study_nonparallel;
load(fullfile(pwd, 'driver.bin'));
values = search_data.threat_data.cell_data(:, 4);
n_v = search_data.n_vertices;
save('-binary', fullfile(ipas_out, sprintf('raw_%d.mat', ipas_seed)), 'sim_data_record', ...
     'values', 'n_v', 'ipas_seed');
cd(ipas_out);
confirm_recursive_rmdir(false);
rmdir(ipas_work, 's');
export_field(ipas_out, ipas_seed);
