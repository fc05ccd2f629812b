% Writes OUT_DIR/field_SEED.txt and OUT_DIR/field_SEED.bin from OUT_DIR/raw_SEED.mat (saved by
% run_field.m): the record `ipas bench authors-waiting` reads.
function export_field(ipas_out, ipas_seed)
load(fullfile(ipas_out, sprintf('raw_%d.mat', ipas_seed)));
r = sim_data_record(1);
c0 = r.coeffs.coeff_peaks_0;
cf = r.coeffs.coeff_peaks_f;
f = fopen(fullfile(ipas_out, sprintf('field_%d.txt', ipas_seed)), 'w');
fprintf(f, '# Authors'' Sec. 6.2.1 study script, Octave rand(''twister'', %d).\n', ipas_seed);
fprintf(f, '# Coefficient rows as in their script: weight, mu_x, mu_y, sigma_x, sigma_y.\n');
fprintf(f, '# Costs are theirs: t_step times the (3.2) cost ipas plans with.\n');
fprintf(f, 'seed %d\n', ipas_seed);
fprintf(f, 'n_peaks %d\n', r.coeffs.n_peaks);
fprintf(f, 'min_assigned %.17g\n', r.coeffs.min_assigned);
fprintf(f, 'max_assigned %.17g\n', r.coeffs.max_assigned);
fprintf(f, 'wait_weight %.17g\n', r.weights.wait);
fprintf(f, 'move_weight %.17g\n', r.weights.move);
fprintf(f, 'cost_nowait %.17g\n', r.costs.nowait);
fprintf(f, 'cost_wait %.17g\n', r.costs.wait);
fprintf(f, 'cost_wait_loose %.17g\n', r.costs.wait_check);
fprintf(f, 'waits %d\n', sum(diff(r.paths.wait.v(1:end-1)) == 0));
fprintf(f, 'waits_loose %d\n', sum(diff(r.paths.wait_check.v(1:end-1)) == 0));
fprintf(f, 'seconds_nowait %.6g\n', r.compute_time.nowait);
fprintf(f, 'seconds_wait %.6g\n', r.compute_time.wait);
fprintf(f, 'seconds_wait_loose %.6g\n', r.compute_time.wait_check);
for k = 1:size(c0, 2)
  fprintf(f, 'initial %.17g %.17g %.17g %.17g %.17g\n', c0(:, k));
end
for k = 1:size(cf, 2)
  fprintf(f, 'final %.17g %.17g %.17g %.17g %.17g\n', cf(:, k));
end
for idx = 1:997:numel(values)  % a spread-out sample of the table, for the unit test's fixture
  fprintf(f, 'value %d %d %.17g\n', floor((idx - 1) / n_v), mod(idx - 1, n_v), values(idx));
end
fclose(f);
f = fopen(fullfile(ipas_out, sprintf('field_%d.bin', ipas_seed)), 'w');
fwrite(f, values, 'double');
fclose(f);
end
