% Times the original MATLAB PILCO value.m (J and dJ/dp) on the bench problem under GNU Octave, the
% other side of the speed ratio in docs/BENCHMARKS.md. Run by host_tools/bench/compare-octave:
%   octave --no-gui --eval "time_value('PILCO_DIR', 'BENCH_JSON', 'PATCHED_DIR', REPS)"
% PILCO_DIR: a checkout of UCL-SML/pilco-matlab (never part of this tree). PATCHED_DIR holds
% base/propagated.m with its variable `do` (an Octave keyword) renamed, the only change Octave
% needs (../shared/docs/reference-vectors.md section 8). Prints one line per call and the median.
function time_value(pilco_dir, bench_json, patched_dir, reps)
  addpath(fullfile(pilco_dir, 'base'), fullfile(pilco_dir, 'control'), fullfile(pilco_dir, 'gp'), ...
          fullfile(pilco_dir, 'loss'), fullfile(pilco_dir, 'util'));
  addpath(patched_dir);  % after the others: first on the path, shadows base/propagated.m
  b = jsondecode(fileread(bench_json)).data;

  dynmodel.inputs = b.inputs; dynmodel.targets = b.targets; dynmodel.hyp = b.hyp;
  dynmodel.fcn = @gp0d;
  plant.angi = reshape(b.plant.angi, 1, []); plant.poli = reshape(b.plant.poli, 1, []);
  plant.dyni = reshape(b.plant.dyni, 1, []); plant.difi = reshape(b.plant.difi, 1, []);
  plant.prop = @propagated;
  cost.fcn = @lossSat; cost.z = b.cost.z(:); cost.W = b.cost.W; cost.gamma = b.cost.gamma;
  policy.fcn = @(policy, m, s) conCat(@congp, @gSin, policy, m, s);
  policy.maxU = reshape(b.rbf.maxU, 1, []);
  policy.p.inputs = b.rbf.inputs; policy.p.targets = b.rbf.targets; policy.p.hyp = b.rbf.hyp;
  m0 = b.m0(:); S0 = b.S0; H = b.H;

  [J, dJdp] = value(policy.p, m0, S0, dynmodel, policy, plant, cost, H);  % parse and warm the caches
  if abs(J - b.rbf.J) > 1e-9 * abs(b.rbf.J)
    error('time_value: J = %.15g differs from the bench file''s %.15g', J, b.rbf.J);
  end
  t = zeros(1, reps);
  for r = 1:reps
    tic; [J, dJdp] = value(policy.p, m0, S0, dynmodel, policy, plant, cost, H); t(r) = toc;
    printf('value.m J + dJdp: %.4f s\n', t(r));
  end
  printf('median %.4f s over %d calls (J = %.15g)\n', median(t), reps, J);
end
