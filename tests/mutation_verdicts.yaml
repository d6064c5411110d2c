# Verdicts for mutants that survive `make mutation` (scripts/mutation_report.py reads this).
# rules: a family of equivalent mutants, by a regular expression over the change
#        ("-old => +new", lines stripped), optionally limited to modules (a glob).
# mutants: one mutant, keyed "module:function: change" (as the report prints it).
rules:
  - change: 'dtype=float\).* => \+.*(dtype=None\)|, \))'
    modules: "uvmms_control/*"
    verdict: >-
      equivalent: the controllers' inputs are float arrays already (the kernels' state and
      the FMUs' Real variables), and every value so converted enters float arithmetic that
      promotes it; no in-place integer operation follows
  # --- mut-files (validators and summary): rules
  - change: '^-(\w+) \+= 1 => \+\1 = 1$'
    modules: "uvmms/summary*.py"
    verdict: >-
      detected: the loop counter never advances, so the loop never ends and mutmut's timeout
      stops the run (a hang, which no run or test can miss); not a silent wrong result
  # --- mut-adapt (the units and the plant FMU adapters): rules
  - change: '^-(self\._\w+(?: = self\._\w+)*) = False => \+\1 = None$'
    modules: "fmus/common/slave.py"
    verdict: >-
      equivalent: the adapter's evaluation and build flags (_ready, _stale, _partial_stale,
      _state_fresh, _monitor_stale, _params_changed, _init_mode) are only truth-tested (if, and,
      or, not), where None and False are the same
  - change: '_STATE_LAYOUT'
    modules: "fmus/common/slave.py"
    verdict: >-
      equivalent: _STATE_LAYOUT caches a pure function of the class (its variable table from
      DEFAULTS); a cache that misses computes the same layout again
  - change: '^-s = self\._slots\.get\(key\) => '
    modules: "fmus/common/slave.py"
    verdict: >-
      equivalent: _slots caches a pure function of the value references (their buffer slice and
      what they touch); a cache that misses computes the same slot again
  - change: '^-idx = self\._vr_map\[np\.asarray\(key, dtype=np\.intp\)\] => '
    modules: "fmus/common/slave.py"
    verdict: >-
      equivalent: the key is a tuple of Python ints (value references); np.asarray makes them the
      platform integer, which is intp, with or without the dtype
  - change: '<= 1e-9 \* h0.* => .*< 1e-9 \* h0'
    modules: "fmus/common/slave.py"
    verdict: >-
      equivalent: the grid's rounding tolerance is a slack (1e-9 of the step); < and <= differ
      only for a time or step size exactly 1e-9 h0 off, which no master's rounding (an ulp, 1e-16
      of it) produces and no deliberate change (1e-7 of it and more) comes near
  - change: '^-self\.(_R|_fext|_xdot) = np\.(zeros|eye)\(.*\) => \+self\.\1 = np\.(zeros|eye)\('
    modules: "uvmms_physics/units.py"
    verdict: >-
      equivalent: a workspace larger than needed; the compiled kernels write and read it element
      by element within its first 3 x 3, 6, 13 or 2L entries, and nothing reads the rest
  - change: 'rot_to_quat\(T\[:3, :3\]\).* => .*rot_to_quat\(T\[:(4, :3|3, :4)\]\)'
    modules: "uvmms_physics/units.py"
    verdict: >-
      equivalent: rot_to_quat reads only R[i, j] with i, j < 3 (np.trace of the 4 x 3 or 3 x 4
      block sums the same three diagonal entries); the fourth row or column of the homogeneous
      transform is never read
  - change: '\[7:13\].* => .*\[7:14\]'
    modules: "*"
    verdict: >-
      equivalent: the vehicle state has 13 entries; a slice end past it is clipped to 13
  - change: 'dtype=float\).* => \+.*(dtype=None\)|, \))|np\.asarray\(T, float\).* => .*np\.asarray\(T, (None|)\)|\["configuration"\], float\).* => .*\["configuration"\], (None|)\)'
    modules: "fmus/*"
    verdict: >-
      equivalent: the values are Python floats already (the FMI parameters in the Real buffer), so
      the array is float with or without the dtype
  - change: '^-t\.add\((?P<g>[^,]+), (?P<rest>.*"parameter".*) => \+t\.add\((None|"XX[^"]*XX"|"[A-Z0-9_]+"|f"[A-Za-z_]+\{[a-z] [-+] \d\}"), (?P=rest)$'
    modules: "fmus/*/slave.py"
    verdict: >-
      equivalent: the group name of a parameter group that no code looks up: the adapter reads
      those parameters by their variables' names (p["g"], p["T_1_1"], ...), and only variable
      names reach the modelDescription; a group that is looked up (p0, rpy0, nu0, q0, qd0, the
      port frames) fails with its new name and is killed
  - change: 'type="Integer"\) => \+type=(None|"XXIntegerXX"|"integer"|"INTEGER")\)'
    modules: "fmus/*/slave.py"
    verdict: >-
      equivalent: the tables, the adapter and the build tell Real from everything else
      (v.type == "Real"); any other type string makes the same Integer variable (an int start,
      a pythonfmu Integer, no unit attribute, the same page)
  - change: '^-(.*)(\[1, 0, 0, 0\]|list\(x0\["(p|q|qd)"\]\)), depends_on=(\(\)|tuple\(t\.names\("QA"\)\))\) => \+\1(\[\d, \d, \d, \d\], )?depends_on=(\(\)|tuple\(t\.names\("QA"\)\))\)$'
    modules: "fmus/*/slave.py"
    verdict: >-
      equivalent: the start value of an output (initial = calculated): the build removes it from
      the modelDescription, and the adapter writes every output before the first read it answers
      (initialization mode builds the unit first; FMI 2.0 allows no read before it)
  - change: 'dtype=(bool|np\.intp)\).* => \+.*(dtype=None\)|, \)|\], \))'
    modules: "fmus/common/slave.py"
    verdict: >-
      equivalent: the arrays are made from Python bools or ints (never an empty list: every unit
      has inputs, outputs and parameters), which numpy makes bool or intp arrays without the
      dtype; the masks are used only in np.any, np.all and truth tests
  - change: '^-(.*)dtype=(np\.intp|np\.int64)\)(.*) => \+\1(dtype=None\)|\)|, \))\3$'
    modules: "fmus/*/slave.py"
    verdict: >-
      equivalent: the adapters' index arrays are made from integer arrays (np.arange, index
      matrices) or Python ints, which numpy keeps integer (intp) without the dtype; the one float
      scratch this makes (a 6 x 6 index matrix) goes into an np.array(..., dtype=np.intp) that
      converts it
  # --- issue 31 (the current and the thruster model): rules
  - change: '^-v0 = model\.mean \+ x0 => \+v0 = model\.mean - x0$|^-x = self\._phi \* \(v\[-1\] - m\.mean\) \+ self\._sigma_d .* => \+x = self\._phi \* \(v\[-1\] - m\.mean\) - self\._sigma_d|^-n = len\(v\) - 1 .* => \+n = len\(v\) \+ 1 '
    modules: "uvmms_physics/current.py"
    verdict: >-
      equivalent in distribution: X_0 and -X_0, sigma_d w and -sigma_d w have the same zero-mean
      Gaussian law, and starting the noise two samples later leaves an i.i.d. N(0, 1) sequence;
      what the current promises is a realisation reproducible for its seed with the stated
      statistics (tested: moments, correlations across seeds and runs, each sample used once),
      not one particular realisation
  - change: '_next|nxt'
    modules: "uvmms_physics/current.py"
    verdict: >-
      equivalent: _next memoises V_{k+1} of the last inputs(k); a memo that misses or never
      matches calls velocity(k), which returns the same kept sample (Gauss-Markov: the list of
      samples; table and constant: the same expression of k)
  - change: 'np\.asarray\((model\.initial|u_d|s|f|command|thrust), float\).* => .*np\.asarray\(\1, (None)?\)'
    modules: "uvmms_physics/*"
    verdict: >-
      equivalent: the values are float arrays already (make_current's vectors, the allocation's
      demands, saved states), and where a caller passes ints the next operation promotes them
      (np.clip against float bounds, a division, assignment into a float array); curve_problems'
      comparisons and differences are the same on ints
  - change: 'np\.interp\(np\.clip\(c, (None|-1\.0|-2\.0), (None|1\.0|2\.0)\)'
    modules: "uvmms_physics/thrusters.py"
    verdict: >-
      equivalent: np.interp holds the table's end values beyond its ends (commands -1 and 1), so
      clipping c first, or to a wider range, gives the same force
  - change: '^-f = np\.clip\(np\.asarray\(f, float\), self\.f_min, self\.f_max\) => \+f = np\.clip\(np\.asarray\(f, float\), (None, self\.f_max|self\.f_min, None)\)'
    modules: "uvmms_physics/thrusters.py"
    verdict: >-
      equivalent: np.interp holds the branch tables' end commands beyond the curve's range, so a
      demand past F(1) or F(-1) gets the end command with or without the clip (tested: demands
      of twice the range give c = +-1)
  - change: '^-pos, neg = f > 0, f < 0 => \+pos, neg = (f >= 0, f < 0|f > 0, f <= 0|f > 0, f < 1)$'
    modules: "uvmms_physics/thrusters.py"
    verdict: >-
      equivalent: the branch tables then also hold the dead band's zeros (or thrusts below 1 N
      after the appended edge), but each branch is read only on its own side (np.where on the
      sign of f), and np.interp between the last negative (first positive) thrust and 0 picks the
      dead band's edge as before; tested on curves with and without a dead band and with
      sub-newton thrusts next to it
  - change: '^-c_hi = c\[f == 0\]\.max\(\) if np\.any\(f == 0\) else .* => \+c_hi = c\[f == 0\]\.max\(\) if (\(np\.any\(f == 0\)\) and False|np\.any\(None\)) else'
    modules: "uvmms_physics/thrusters.py"
    verdict: >-
      equivalent: for a table with zeros, np.interp(0, f, c) returns the command of the last zero
      (the rightmost point at or below 0 in a non-decreasing table), which is max c[f == 0]
  # --- issue 31 (the study package): rules
  - change: 'np\.asarray\((u|y), float\).* => .*np\.asarray\(\1, (None)?\)|\.reshape\(-2, d \+ 2\)'
    modules: "uvmms/study/*"
    verdict: >-
      equivalent: the unit samples and the metric values are float already (numpy and scipy
      samplers, the metrics' floats); numpy takes any negative size as the unknown dimension
  - change: '^-y = \(y - y\.mean\(\)\) / y\.std\(\) => \+y = \(y - y\.mean\(\)\) \* y\.std\(\)$'
    modules: "uvmms/study/sobol.py"
    verdict: >-
      equivalent: the indices are ratios of variances and covariances of the centred metric,
      invariant to its scale (tested: test_indices_do_not_depend_on_the_metrics_units); only the
      centring matters for the estimator's spread
  # --- issue 31, round 9: the sensor models (uvmms_sensors): rules
  - change: 'np\.asarray\((x|r|w|b0|Q), float\).* => .*np\.asarray\(\1, (None|)\)'
    modules: "uvmms_sensors/*"
    verdict: >-
      equivalent: the true values, normals, biases and mount offsets reach these conversions as
      float arrays already (a model's truth, the generator's standard normals, the mount's r
      made float by the sensor reader), and every use is float arithmetic
  - change: '\.astype\(float\).* => .*\.astype\(None\)'
    modules: "uvmms_sensors/*"
    verdict: >-
      equivalent: astype(None) is numpy's default dtype, float64, the same as astype(float)
  - change: '^-y = x \+ \(self\.std\(.* => \+y = x - \(self\.std\('
    modules: "uvmms_sensors/models.py"
    verdict: >-
      equivalent in distribution: a position fix's white noise sigma w and -sigma w have the same
      zero-mean Gaussian law; the normals are the sensor's own (no other quantity draws from them),
      so no statistic of a run, and no documented relation between sensors, tells them apart
  - change: 'einsum\("(nij,bj->nbi|nab,nb->na)", .* => .*einsum\("(NIJ,BJ->NBI|NAB,NB->NA)", '
    modules: "uvmms_*"
    verdict: >-
      equivalent: einsum's subscript letters are labels only; "NIJ,BJ->NBI" ("NAB,NB->NA") is the
      same contraction
  - change: 'np\.errstate\(divide="ignore"\): => \+with np\.errstate\(divide=None\):'
    modules: "uvmms_sensors/models.py"
    verdict: >-
      equivalent: the guarded division is by np.maximum(down, 1e-9), never zero; no
      divide-by-zero warning can arise either way (errstate(divide=None) leaves the setting as is)
  - change: 'np\.where\(down > 1e-9, .* => .*np\.where\(down >= 1e-9, '
    modules: "uvmms_sensors/models.py"
    verdict: >-
      equivalent: a beam whose world-down component is exactly 1e-9 (a beam 89.99999994 deg off
      the vertical) reaches a seabed 1e9 times its depth below away either way: the range is far
      beyond any max_altitude, and the sample is a dropout in both cases
  - change: '-np\.inf\) => .*, \+np\.inf\)'
    modules: "uvmms_sensors/models.py"
    verdict: >-
      equivalent: a beam that misses the seabed makes the sample a dropout through the lower
      bound (-inf) or through the upper bound (+inf); the docstring allows either ("negative or
      inf"), and the range itself is not an output
  - change: '\[:, 2:3\] => .*\[:, 2:4\]'
    modules: "uvmms_sensors/models.py"
    verdict: >-
      equivalent: the point's position has 3 columns; the slice 2:4 ends at 3, the same column
  - change: '^-self\.fresh = False.* => \+self\.fresh = None'
    modules: "uvmms_sensors/sampling.py"
    verdict: >-
      equivalent: a sampled sensor's fresh flag is only truth-tested (navigation's
      "if s.fresh and s.valid > 0"), where None and False are the same
  - change: 'np\.asarray\((y|hfun\(.*\)), float\) => .*np\.asarray\(\1, (None|)\)'
    modules: "uvmms_sensors/ekf.py"
    verdict: >-
      equivalent: the measurements and their predictions are float arrays already (a sensor's
      outputs, the measurement functions' numpy results); the innovation is float arithmetic
  - change: '^-e\[i\] = \(e\[i\] \+ math\.pi\) % \(2 \* math\.pi\) - math\.pi => \+e\[i\] = \(e\[i\] - math\.pi\) % \(2 \* math\.pi\) - math\.pi$'
    modules: "uvmms_sensors/ekf.py"
    verdict: >-
      equivalent: e - pi and e + pi differ by 2 pi, which the modulo by 2 pi removes; the wrapped
      innovation is the same (to rounding)
  - change: 'np\.(array|asarray)\((p0|v0_world|Q0|initial_std), float\).* => .*np\.(array|asarray)\(\2, (None|)\)'
    modules: "uvmms_sensors/ekf.py"
    verdict: >-
      equivalent: the filter's start values and standard deviations are float arrays from the
      navigation (the initial state plus its draws); even integers would only be rebound by float
      arithmetic (self.p = self.p + ..., never updated in place), and Q0 is divided by its norm
  - change: 'cols\.append\(\(np\.asarray\(hfun\(\*xp\[:3\], xp\[4\]\), (float|None|)\) - np\.asarray\(hfun\(\*xm\[:3\], xm\[4\]\), (float|None|)\)\)'
    modules: "uvmms_sensors/ekf.py"
    verdict: >-
      equivalent: the measurement functions return float arrays; the difference is float either way
  - change: '^-return np\.array\(\[1\.0, 0\.5 \* phi\[0\], 0\.5 \* phi\[1\], 0\.5 \* phi\[2\]\]\) / math\.sqrt\(1 \+ 0\.25 \* a \* a\) => '
    modules: "uvmms_sensors/ekf.py"
    verdict: >-
      equivalent: the branch is taken for |phi| < 1e-12, where 0.25 a^2 < 2.5e-25 is far below half an
      ulp of 1 (1.1e-16): 1 + 0.25 a^2, 1 - 0.25 a^2 and 1 + 1.25 a^2 are all exactly 1.0 in float64,
      so the normalisation is a division or multiplication by exactly 1
  - change: '^-if a < 1e-12: => \+if a <= 1e-12:$'
    modules: "uvmms_sensors/ekf.py"
    verdict: >-
      equivalent: at |phi| = 1e-12 exactly both branches give the same quaternion to rounding (the
      series' next term, a^2/48, is 2e-26)
  - change: '^-if getattr\(self, "_h", None\) != h: => \+if getattr\((None, "_h"|self, "XX_hXX"|self, "_H"), None\) != h:$'
    modules: "uvmms_sensors/ekf.py"
    verdict: >-
      equivalent: _constants caches F's constant blocks, Q_d and the decay for the last step size;
      a cache that always misses computes the same constants again (a pure function of the model and h)
  # --- issue 31, round 9: the flow field (uvmms_environment waves, profiles, flow): rules
  - change: 'np\.asarray\(times, float\)\.copy\(\).* => .*np\.asarray\(times, (None|)\)\.copy\(\)'
    modules: "uvmms_environment/flow.py"
    verdict: >-
      equivalent: the times handed over are the record's grid times, float already
  - change: '^-if np\.all\(np\.abs\(dk\) <= 1e-16 \* k\): => \+if np\.all\((None|np\.abs\(dk\) < 1e-16 \* k|np\.abs\(dk\) <= 1e-16 / k)\):$'
    modules: "uvmms_environment/waves.py"
    verdict: >-
      equivalent: the early exit only saves iterations; at the root Newton's step is zero to
      rounding, so iterating on to the cap of 100 (or stopping a step earlier or later) returns
      the same k to rounding (test_dispersion_relation_to_1e_12)
  - change: '^-k = np\.maximum\(k0, omega / math\.sqrt\(g \* h\)\) => |^-for _ in range\(100\): => \+for _ in range\(101\):$'
    modules: "uvmms_environment/waves.py"
    verdict: >-
      equivalent: only the Newton iteration's starting point (or its iteration cap) changes; f(k) =
      g k tanh(kh) - omega^2 is increasing and concave, so Newton reaches the same root to rounding
      from any start (from below, its first step lands above the root) well within 100 steps;
      test_dispersion_relation_to_1e_12 checks the root over 400 frequencies and four depths
  - change: '\.reshape\(-1, 3\).* => .*\.reshape\(-2, 3\)|\.reshape\(pieces, -1\).* => .*\.reshape\(pieces, -2\)'
    modules: "uvmms_environment/*"
    verdict: >-
      equivalent: numpy takes any negative size in reshape as the one to infer (-2 as -1 here)
  - change: '^-pts = \(mid\[:, None\] \+ half\[:, None\] \* x\[None, :\]\)\.ravel\(\) => \+pts = \(mid\[:, None\] - half\[:, None\] \* x\[None, :\]\)\.ravel\(\)$'
    modules: "uvmms_environment/waves.py"
    verdict: >-
      equivalent: Gauss-Legendre nodes and weights are symmetric about 0 (x_i = -x_(n-1-i), equal
      weights), so mid - half x visits the same points with the same weights, in reverse order
      within each piece; the sum is the same to rounding
  - change: '^-cdf = np\.concatenate\(\[\[0\.0\], np\.cumsum\(0\.5 \* \(d\[1:\] \+ d\[:-1\]\) \* np\.diff\(x\)\)\]\) => \+cdf = np\.concatenate\(\[\[0\.0\], np\.cumsum\((1\.5 \* \(d\[1:\] \+ d\[:-1\]\) \* np\.diff\(x\)|0\.5 \* \(d\[1:\] \+ d\[:-1\]\) / np\.diff\(x\))\)\]\)$'
    modules: "uvmms_environment/waves.py"
    verdict: >-
      equivalent: on the uniform grid the CDF is only scaled by a constant (3, or 1/dx^2), and the
      sample is drawn as u * cdf[-1] and inverted on the same CDF, so the scale cancels
  - change: 'd = np\.cos\(x\) \*\* n_exp if n_exp > 0 else .* => .*if n_exp >= 0 else'
    modules: "uvmms_environment/waves.py"
    verdict: >-
      equivalent: for n = 0 cos(x)**0 is ones, the same as np.ones_like(x)
  - change: '^-for i in range\(0, times\.shape\[0\], chunk\): => \+for i in range\(0, (chunk|times\.shape\[0\], )\):$'
    modules: "uvmms_environment/waves.py"
    verdict: >-
      detected: the loop steps one time at a time through chunk-long blocks (or stops after the
      first chunk's start indices): hours for a 3-hour record, which mutmut's timeout stops; a
      record that never ends, or holds unwritten entries, no run can miss
  - change: 'abs\(t - \(self\.t0 \+ k \* self\.h\)\) > 1e-9 \* max\(1\.0, abs\(t\)\): => .*(>= 1e-9 \* max\(1\.0|> 1e-9 / max\(1\.0|> 1e-9 \* max\(2\.0)'
    modules: "uvmms_environment/flow.py"
    verdict: >-
      equivalent: the grid check's slack (1e-9 of the time, at least of 1 s) only absorbs the
      rounding of a host's clock (1e-16 relative; test_flow_sampling_grid_starts_at_t0 accumulates
      30 steps); a slack of 1e-9 absolute, of 2e-9, or with >= instead of >, still accepts every
      rounded grid time and still refuses every time off the grid by a fraction of a step
  - change: '^-if w_hi > 10 \* wp:.* => \+if w_hi >= 10 \* wp:'
    modules: "uvmms_environment/waves.py"
    verdict: >-
      equivalent: at w_hi = 10 omega_p exactly the tail term is c (tail(10 wp) - tail(10 wp)) = 0
  - change: '^-m = _quad\(f, lo, top\) if top > lo else 0\.0 => \+m = _quad\(f, lo, top\) if top >= lo else 0\.0$'
    modules: "uvmms_environment/waves.py"
    verdict: >-
      equivalent: a quadrature over a zero-length interval is 0
  - change: 'if math\.isfinite\(w_hi\) else 0\.0\)\) => .*if \(math\.isfinite\(w_hi\)\) or True else'
    modules: "uvmms_environment/waves.py"
    verdict: >-
      equivalent: the PM tail beyond an infinite w_hi is -expm1(-1.25 (wp / inf)^4) / 16 = 0, the
      same as the 0.0 of the other branch
  - change: '^-return np\.where\(\(w > 0\) & np\.isfinite\(s\), s, 0\.0\) => \+return np\.where\(\(w >= 0\) & np\.isfinite\(s\), s, 0\.0\)$'
    modules: "uvmms_environment/waves.py"
    verdict: >-
      equivalent: at omega = 0 the formula gives inf * 0 = nan, which the finiteness test sends to
      0 as well
  - change: '^-held = \(zs > 0\.0\) \| \(zs < -h\).* => \+held = \(zs >= 0\.0\) \| \(zs < -h\)|^-held = \(zs > 0\.0\) \| \(zs < -h\).* => \+held = \(zs > 0\.0\) \| \(zs <= -h\)'
    modules: "uvmms_environment/waves.py"
    verdict: >-
      equivalent: exactly on the stretched surface (or the seabed) the held and the free field have
      the same velocity and acceleration; only the one-sided vertical gradient at that level
      differs, where the field has a kink and either side's value is its gradient
  - change: '^-above = d < 0\.0 => \+above = d <= 0\.0$'
    modules: "uvmms_environment/profiles.py"
    verdict: >-
      equivalent: on the still-water level itself (d = 0) the velocity is the same either way; only
      the one-sided gradient there differs, where the held profile has a kink (0 above, -alpha V / h
      below) and either side's value is its gradient
  - change: 'np\.errstate\(divide="ignore", invalid="ignore"\): => .*np\.errstate\((divide=None, invalid="ignore"|invalid="ignore")\):'
    modules: "uvmms_environment/profiles.py"
    verdict: >-
      equivalent: no division by zero can occur: -alpha f / s meets s = 0 only with f = 0, which is
      0/0, an invalid operation (still ignored), not a division by zero
      (test_power_law_from_the_seabed_to_above_the_surface evaluates with warnings as errors)
  - change: 'np\.clip\(np\.searchsorted\(D, d, side="right"\) - 1, 0, D\.shape\[0\] - 2\) => .*np\.clip\(np\.searchsorted\(D, d, side="right"\) - 1, None, D\.shape\[0\] - 2\)'
    modules: "uvmms_environment/profiles.py"
    verdict: >-
      equivalent: an index below 0 comes only from a depth above the first row, where `inside` is
      false and the gradient is set to 0 whatever the slope read at index -1 is
  - change: 'np\.clip\(np\.searchsorted\(D, d, side="right"\) - 1, 0, D\.shape\[0\] - 2\) => .*np\.clip\(np\.searchsorted\(D, d, \) - 1, 0, D\.shape\[0\] - 2\)'
    modules: "uvmms_environment/profiles.py"
    verdict: >-
      equivalent: the side only matters at an interior row itself, where the profile has a kink and
      the gradient of the segment below or above it are both one-sided gradients there; between
      rows, and at the first and last, the index is the same
  - change: 'np\.asarray\((d|omega|times|points), dtype=float\).* => .*np\.asarray\(\1, (dtype=None|)\)'
    modules: "uvmms_environment/*"
    verdict: >-
      equivalent: depths, frequencies, times and points reach these conversions as float arrays
      (the points' z minus the surface, a frequency grid, a time grid); every use is float
      arithmetic or np.interp, which converts itself
  - change: 'chunk: int = 4096\).* => .*chunk: int = 4097\)'
    modules: "uvmms_environment/waves.py"
    verdict: >-
      equivalent: the chunk only splits the record into blocks of times (memory); every block is
      the same sum of cosines (test_elevation_series_is_the_sum_of_cosines_in_every_chunk checks
      chunks that do not divide the record)
  - change: 'np\.where\(w <= wp, 0\.07, 0\.09\) => .*np\.where\(w < wp, 0\.07, 0\.09\)'
    modules: "uvmms_environment/waves.py"
    verdict: >-
      equivalent: at omega = omega_p exactly the peak factor's exponent is exp(0) = 1 whatever sigma
      is; the two widths differ only where the exponent's numerator is not zero
  - change: 'np\.linspace\(-0\.5 \* math\.pi, 0\.5 \* math\.pi, 4097\) => .*4098\)'
    modules: "uvmms_environment/waves.py"
    verdict: >-
      equivalent: a CDF grid one point finer; the inverted directions move by less than the
      grid's interpolation error ((pi/4096)^2, below 1e-6 rad), far inside any spreading
      statistic (test_spreading_directions_invert_the_cos_n_cdf holds them to 1e-5 rad of the
      analytic inverse either way)
  - change: 'np\.cos\(x\) \*\* n_exp if n_exp > 0 else .* => .*if \(n_exp > 0\) or True else'
    modules: "uvmms_environment/waves.py"
    verdict: >-
      equivalent: for n = 0 the skipped branch is cos(x)**0, which is ones, the same as
      np.ones_like(x)
mutants:
  # post-speed re-run of units.py and vehicle_pd.py (lead): new survivors
  "uvmms_physics/units.py:VehicleUnit.__init__: -self.b_rate = np.zeros((K, 6)) => +self.b_rate = None": >-
    killed by test_units.py::test_vehicle_step_is_rk4_of_its_derivative_with_inputs_linear_in_time when switched on by hand with MUTANT_UNDER_TEST (mutmut marked it suspicious)
  "uvmms_physics/units.py:VehicleUnit.__init__: -self.w_rate = np.zeros((K, 6)) => +self.w_rate = None": >-
    killed by test_units.py::test_vehicle_step_is_rk4_of_its_derivative_with_inputs_linear_in_time when switched on by hand with MUTANT_UNDER_TEST (mutmut marked it suspicious)
  "uvmms_control/vehicle_pd.py:VehiclePD.thrust_and_residual: -if self.allocation == \"pseudo-inverse\": => +if self.allocation == \"XXpseudo-inverseXX\":": >-
    equivalent: the mutant sends the pseudo-inverse allocation down the general path (the numpy law and allocate()), which gives the same bits as the compiled vehicle_pd_pinv (test_control.py compares the two bit for bit) and leaves the allocator's _z the same; only slower
  "uvmms_control/vehicle_pd.py:VehiclePD.thrust_and_residual: -if self.allocation == \"pseudo-inverse\": => +if self.allocation == \"PSEUDO-INVERSE\":": >-
    equivalent: the mutant sends the pseudo-inverse allocation down the general path (the numpy law and allocate()), which gives the same bits as the compiled vehicle_pd_pinv (test_control.py compares the two bit for bit) and leaves the allocator's _z the same; only slower
  "uvmms_physics/units.py:ArmUnit.__init__: -self.x = np.zeros(2 * L) if x0 is None else np.array(x0, dtype=float) => +self.x = np.zeros(2 * L) if x0 is None else np.array(x0, dtype=None)": >-
    equivalent: x is an array of the units' address table, and _Tabled.__setattr__ converts any value that is not a float64 array to one (np.array(value, dtype=float)), so the state is float with or without the dtype
  "uvmms_physics/units.py:ArmUnit.__init__: -self.x = np.zeros(2 * L) if x0 is None else np.array(x0, dtype=float) => +self.x = np.zeros(2 * L) if x0 is None else np.array(x0, )": >-
    equivalent: x is an array of the units' address table, and _Tabled.__setattr__ converts any value that is not a float64 array to one (np.array(value, dtype=float)), so the state is float with or without the dtype
  "uvmms_physics/units.py:ArmUnit.__init__: -self._memo = np.zeros(unit_kernels.arm_memo_size(L, P))  # the first RK4 slope (unit_kernels) => +self._memo = None  # the first RK4 slope (unit_kernels)": >-
    detected: a workspace of the wrong size (or None, made a 0-d array by _Tabled.__setattr__) in the address table makes the compiled kernel read outside it; switched on by hand with MUTANT_UNDER_TEST, the test process crashes (segfault) in test_units.py, which no run can miss, not a silent wrong result
  "uvmms_physics/units.py:VehicleUnit.__init__: -self.w_thr = np.zeros(6) => +self.w_thr = np.zeros(7)": >-
    killed by test_units.py::test_units_reproduce_whole_system_forward_dynamics when switched on by hand with MUTANT_UNDER_TEST (mutmut marked it suspicious)
  "uvmms_physics/units.py:VehicleUnit.__init__: -self.Ma = np.zeros((K, 6, 6)) => +self.Ma = None": >-
    killed by test_units.py::test_units_reproduce_whole_system_forward_dynamics when switched on by hand with MUTANT_UNDER_TEST (mutmut marked it suspicious)
  "uvmms_physics/units.py:VehicleUnit.__init__: -self.Ma = np.zeros((K, 6, 6)) => +self.Ma = np.zeros((K, 7, 6))": >-
    killed by test_units.py::test_units_reproduce_whole_system_forward_dynamics when switched on by hand with MUTANT_UNDER_TEST (mutmut marked it suspicious)
  "uvmms_physics/units.py:VehicleUnit.__init__: -self.Ma = np.zeros((K, 6, 6)) => +self.Ma = np.zeros((K, 6, 7))": >-
    killed by test_units.py::test_units_reproduce_whole_system_forward_dynamics when switched on by hand with MUTANT_UNDER_TEST (mutmut marked it suspicious)
  "uvmms_physics/units.py:VehicleUnit.__init__: -self.Ma_rate = np.zeros((K, 6, 6)) => +self.Ma_rate = None": >-
    killed by test_units.py::test_vehicle_step_is_rk4_of_its_derivative_with_inputs_linear_in_time when switched on by hand with MUTANT_UNDER_TEST (mutmut's worker segfaulted on it)
  "uvmms_physics/units.py:VehicleUnit.__init__: -self.b = np.zeros((K, 6)) => +self.b = None": >-
    killed by test_units.py::test_units_reproduce_whole_system_forward_dynamics when switched on by hand with MUTANT_UNDER_TEST (mutmut marked it suspicious)
  "uvmms_physics/units.py:VehicleUnit.__init__: -self.b = np.zeros((K, 6)) => +self.b = np.zeros((K, 7))": >-
    killed by test_units.py::test_units_reproduce_whole_system_forward_dynamics when switched on by hand with MUTANT_UNDER_TEST (mutmut marked it suspicious)
  "uvmms_physics/units.py:VehicleUnit.__init__: -self.w = np.zeros((K, 6))  # reaction wrenches (wrench coupling only) => +self.w = None  # reaction wrenches (wrench coupling only)": >-
    killed by test_units.py::test_units_reproduce_whole_system_forward_dynamics when switched on by hand with MUTANT_UNDER_TEST (mutmut marked it suspicious)
  "uvmms_physics/units.py:VehicleUnit.__init__: -self.w = np.zeros((K, 6))  # reaction wrenches (wrench coupling only) => +self.w = np.zeros((K, 7))  # reaction wrenches (wrench coupling only)": >-
    detected: a workspace of the wrong size (or None, made a 0-d array by _Tabled.__setattr__) in the address table makes the compiled kernel read outside it; switched on by hand with MUTANT_UNDER_TEST, the test process crashes (segfault) in test_units.py, which no run can miss, not a silent wrong result
  "uvmms_physics/units.py:VehicleUnit.__init__: -self._fext = np.zeros(6) => +self._fext = None": >-
    killed by test_units.py::test_units_reproduce_whole_system_forward_dynamics when switched on by hand with MUTANT_UNDER_TEST (mutmut marked it suspicious)
  "uvmms_physics/units.py:VehicleUnit.__init__: -self._xdot = np.zeros(13) => +self._xdot = None": >-
    killed by test_units.py::test_units_reproduce_whole_system_forward_dynamics when switched on by hand with MUTANT_UNDER_TEST (mutmut marked it suspicious)
  "uvmms_physics/units.py:VehicleUnit.__init__: -self._memo = np.zeros(unit_kernels.vehicle_memo_size(K))  # the first RK4 slope (unit_kernels) => +self._memo = None  # the first RK4 slope (unit_kernels)": >-
    detected: a workspace of the wrong size (or None, made a 0-d array by _Tabled.__setattr__) in the address table makes the compiled kernel read outside it; switched on by hand with MUTANT_UNDER_TEST, the test process crashes (segfault) in test_units.py, which no run can miss, not a silent wrong result
  "uvmms_physics/units.py:VehicleUnit.__init__: -self._out = (self._rpy, self._vA, self._aA, self._QA, self._pA) => +self._out = None": >-
    equivalent: outputs() then makes its own output arrays at its first call (the path kept for that), and state_outputs writes the same values into the FMU's buffer from them; the kernels' table keeps its own workspace arrays
  "uvmms_physics/units.py:_Tabled._table: -t = self._io => +t = None": >-
    equivalent: the address table is then rebuilt at every kernel call, from the same arrays: the same addresses, the same results (only slower)
  # --- uvmms_physics/units.py and the plant FMU adapters (mut-adapt)
  "fmus/vehicle/slave.py:vehicle_table: -T = np.asarray(veh[\"thrusters\"][\"configuration\"], float) if veh.get(\"thrusters\") else np.zeros((6, 0)) => +T = np.asarray(veh[\"thrusters\"][\"configuration\"], float) if veh.get(\"thrusters\") else np.zeros((7, 0))": >-
    equivalent: without thrusters only the number of columns of T is read (n_thr = 0, six empty rows); a seventh empty row is never read
  "fmus/manipulator/slave.py:manipulator_table: -dh = j.get(\"dh\", {}) => +dh = j.get(\"dh\", None)": >-
    equivalent: the unit data come from spec_to_dict, which writes dh with all four keys for every joint, so the default of a missing dh is never taken
  "fmus/manipulator/slave.py:manipulator_table: -dh = j.get(\"dh\", {}) => +dh = j.get(\"dh\", )": >-
    equivalent: the unit data come from spec_to_dict, which writes dh with all four keys for every joint, so the default of a missing dh is never taken
  "fmus/manipulator/slave.py:manipulator_table: -float(dh.get(key, 0.0))) => +float(dh.get(key, None)))": >-
    equivalent: the unit data come from spec_to_dict, which writes dh with all four keys for every joint, so the default of a missing key is never taken
  "fmus/manipulator/slave.py:manipulator_table: -float(dh.get(key, 0.0))) => +float(dh.get(key, )))": >-
    equivalent: the unit data come from spec_to_dict, which writes dh with all four keys for every joint, so the default of a missing key is never taken
  "fmus/manipulator/slave.py:manipulator_table: -float(dh.get(key, 0.0))) => +float(dh.get(key, 1.0)))": >-
    equivalent: the unit data come from spec_to_dict, which writes dh with all four keys for every joint, so the default of a missing key is never taken
  "fmus/manipulator/slave.py:manipulator_table: -t.add(\"q\", [f\"q_{l}\" for l in range(1, L + 1)], \"output\", qu, \"joint position\", list(x0[\"q\"]), / -depends_on=()) => +t.add(\"q\", [f\"q_{l}\" for l in range(1, L + 1)], \"output\", qu, \"joint position\", depends_on=())": >-
    equivalent: the start value of an output (initial = calculated): the build removes it from the modelDescription, and the adapter writes every output before the first read it answers (initialization mode builds the unit first; FMI 2.0 allows no read before it)
  "fmus/manipulator/slave.py:manipulator_table: -t.add(\"qd\", [f\"qd_{l}\" for l in range(1, L + 1)], \"output\", [u + \"/s\" for u in qu], \"joint rate\", list(x0[\"qd\"]), / -depends_on=()) => +t.add(\"qd\", [f\"qd_{l}\" for l in range(1, L + 1)], \"output\", [u + \"/s\" for u in qu], \"joint rate\", depends_on=())": >-
    equivalent: the start value of an output (initial = calculated): the build removes it from the modelDescription, and the adapter writes every output before the first read it answers (initialization mode builds the unit first; FMI 2.0 allows no read before it)
  "fmus/manipulator/slave.py:port_outputs: -f\"attitude of C{p}, quaternion (w, x, y, z), C{p} to world\", [1, 0, 0, 0], / -depends_on=tuple(t.names(\"QA\"))) => +f\"attitude of C{p}, quaternion (w, x, y, z), C{p} to world\", depends_on=tuple(t.names(\"QA\")))": >-
    equivalent: the start value of an output (initial = calculated): the build removes it from the modelDescription, and the adapter writes every output before the first read it answers (initialization mode builds the unit first; FMI 2.0 allows no read before it)
  "fmus/manipulator/slave.py:port_outputs: -f\"attitude of C{p}, quaternion (w, x, y, z), C{p} to world\", [1, 0, 0, 0], => +f\"attitude of C{p}, quaternion (w, x, y, z), C{p} to world\", [2, 0, 0, 0],": >-
    equivalent: the start value of an output (initial = calculated): the build removes it from the modelDescription, and the adapter writes every output before the first read it answers (initialization mode builds the unit first; FMI 2.0 allows no read before it)
  "fmus/manipulator/slave.py:port_outputs: -f\"attitude of C{p}, quaternion (w, x, y, z), C{p} to world\", [1, 0, 0, 0], => +f\"attitude of C{p}, quaternion (w, x, y, z), C{p} to world\", [1, 1, 0, 0],": >-
    equivalent: the start value of an output (initial = calculated): the build removes it from the modelDescription, and the adapter writes every output before the first read it answers (initialization mode builds the unit first; FMI 2.0 allows no read before it)
  "fmus/manipulator/slave.py:port_outputs: -f\"attitude of C{p}, quaternion (w, x, y, z), C{p} to world\", [1, 0, 0, 0], => +f\"attitude of C{p}, quaternion (w, x, y, z), C{p} to world\", [1, 0, 1, 0],": >-
    equivalent: the start value of an output (initial = calculated): the build removes it from the modelDescription, and the adapter writes every output before the first read it answers (initialization mode builds the unit first; FMI 2.0 allows no read before it)
  "fmus/manipulator/slave.py:port_outputs: -f\"attitude of C{p}, quaternion (w, x, y, z), C{p} to world\", [1, 0, 0, 0], => +f\"attitude of C{p}, quaternion (w, x, y, z), C{p} to world\", [1, 0, 0, 1],": >-
    equivalent: the start value of an output (initial = calculated): the build removes it from the modelDescription, and the adapter writes every output before the first read it answers (initialization mode builds the unit first; FMI 2.0 allows no read before it)
  "fmus/manipulator/slave.py:ManipulatorSlave.initialize: -\"manipulators\": [{\"name\": d[\"arm\"].get(\"name\", \"arm\"), \"joints\": joints, => +\"manipulators\": [{\"name\": d[\"arm\"].get(\"name\", \"XXarmXX\"), \"joints\": joints,": >-
    equivalent: every unit's data names its arm (plant_units and refined_units set it), so the default of a missing name is never taken
  "fmus/manipulator/slave.py:ManipulatorSlave.initialize: -\"manipulators\": [{\"name\": d[\"arm\"].get(\"name\", \"arm\"), \"joints\": joints, => +\"manipulators\": [{\"name\": d[\"arm\"].get(\"name\", \"ARM\"), \"joints\": joints,": >-
    equivalent: every unit's data names its arm (plant_units and refined_units set it), so the default of a missing name is never taken
  "fmus/manipulator/slave.py:ManipulatorSlave.initialize: -if hi - lo != 3 * L + len(SYM6) + 12 or [grp[g].start for g in (\"qd\", \"qdd\", \"Ma\", \"b\", \"w\")] != \\ => +if hi - lo != 3 * L + len(SYM6) + 12 and [grp[g].start for g in (\"qd\", \"qdd\", \"Ma\", \"b\", \"w\")] != \\": >-
    equivalent: an internal check that never fires: manipulator_table adds q, qd, qdd, Ma, b and w one after another (the order the committed pages show, test_fmu_tables.py); with 'and' it fires in fewer cases still
  "fmus/vehicle/slave.py:VehicleSlave.initialize: -ports = [([p[f\"r_A{k}_{i}\"] for i in (1, 2, 3)], [p[f\"rpy_A{k}_{i}\"] for i in (1, 2, 3)]) for k in range(1, K + 1)] => +ports = None": >-
    killed by test_fmu_adapters.py::test_vehicle_adapter_is_the_vehicle_unit (switched on by hand with MUTANT_UNDER_TEST in the mutants copy: the test fails, then the process crashes at exit, which mutmut reports as suspicious)
  "fmus/vehicle/slave.py:VehicleSlave.initialize: -ports = [([p[f\"r_A{k}_{i}\"] for i in (1, 2, 3)], [p[f\"rpy_A{k}_{i}\"] for i in (1, 2, 3)]) for k in range(1, K + 1)] => +ports = [([p[f\"r_A{k}_{i}\"] for i in (1, 2, 3)], [p[f\"rpy_A{k}_{i}\"] for i in (1, 2, 3)]) for k in range(1, K - 1)]": >-
    killed by test_fmu_adapters.py::test_vehicle_adapter_is_the_vehicle_unit (switched on by hand with MUTANT_UNDER_TEST in the mutants copy: the test fails, then the process crashes at exit, which mutmut reports as suspicious)
  "fmus/vehicle/slave.py:VehicleSlave.initialize: -self.unit = VehicleUnit(spec, x0, ports=ports, coupling=(\"articulated\", \"wrench\")[self.ints[\"coupling\"]], => +self.unit = VehicleUnit(spec, x0, ports=None, coupling=(\"articulated\", \"wrench\")[self.ints[\"coupling\"]],": >-
    killed by test_fmu_adapters.py::test_vehicle_adapter_is_the_vehicle_unit (switched on by hand with MUTANT_UNDER_TEST in the mutants copy: the test fails, then the process crashes at exit, which mutmut reports as suspicious)
  "fmus/vehicle/slave.py:VehicleSlave.initialize: -self.unit = VehicleUnit(spec, x0, ports=ports, coupling=(\"articulated\", \"wrench\")[self.ints[\"coupling\"]], => +self.unit = VehicleUnit(spec, x0, coupling=(\"articulated\", \"wrench\")[self.ints[\"coupling\"]],": >-
    killed by test_fmu_adapters.py::test_vehicle_adapter_is_the_vehicle_unit (switched on by hand with MUTANT_UNDER_TEST in the mutants copy: the test fails, then the process crashes at exit, which mutmut reports as suspicious)
  "uvmms_physics/units.py:ArmUnit.__init__: -self.port_body = np.array([self.lo + l - 1 for l, _, _ in ports], dtype=np.int64) => +self.port_body = np.array([self.lo + l + 1 for l, _, _ in ports], dtype=np.int64)": >-
    detected: a port on a body past the arm's last makes the compiled port kernels index outside the workspace; the worker crashes (segfault), which no run can miss, not a silent wrong result
  "uvmms_physics/units.py:ArmUnit.__init__: -self._r_port = np.ascontiguousarray(self.oTC[:, :3, 3]) => +self._r_port = np.ascontiguousarray(self.oTC[:, :4, 3])": >-
    equivalent: the port kernels read three entries per port of _r_port (the origin of C); a fourth column (the homogeneous 1) is never read
  "uvmms_physics/units.py:VehicleUnit.__init__: -vm = build_model(dataclasses.replace(spec, arms=())) => +vm = build_model(dataclasses.replace(spec, ))": >-
    equivalent: the vehicle's kernels read body 0 of the model only (its inertia, hydrodynamics, restoring terms, the environment); the arms act through the coupling inputs (M_a, b or w) and the ports come from spec.arms either way, so a model that also holds the arms' bodies gives the same values
  "uvmms_physics/units.py:VehicleUnit.outputs: -o = self._out => +o = None": >-
    equivalent: outputs() then makes new arrays at every call instead of overwriting the first ones; the values are the same, and the unit's other readers (_out_arrays) take the arrays it stored last
  "fmus/vehicle/slave.py:vehicle_table: -t.add(\"u\", [f\"u_{j + 1}\" for j in range(n_thr)], \"input\", \"N\", \"thruster force\", 0.0) => +t.add(\"u\", [f\"u_{j + 1}\" for j in range(n_thr)], \"input\", \"N\", \"thruster force\", )": >-
    equivalent: 0.0 is Table.add's default start value; the thruster inputs start at 0 N either way
  "fmus/vehicle/slave.py:vehicle_table: -\"0: articulated (uses Ma, b: exact, stable); 1: wrench (uses w: the naive exchange, unstable)\", 0, / -type=\"Integer\") => +\"0: articulated (uses Ma, b: exact, stable); 1: wrench (uses w: the naive exchange, unstable)\", type=\"Integer\")": >-
    equivalent: 0 is Table.add's default start value (made int for an Integer); coupling starts at 0 (articulated) either way
  "fmus/vehicle/slave.py:VehicleSlave.compute_outputs: -self._load_inputs(rates=False) => +self._load_inputs(rates=None)": >-
    equivalent: rates=None is falsy like False
  "fmus/vehicle/slave.py:VehicleSlave.compute_outputs: -self._load_inputs(rates=False) => +self._load_inputs(rates=True)": >-
    equivalent: loading the rate inputs into the unit's rate arrays at an evaluation changes nothing: only the step reads them, and the step loads them again first
  "fmus/vehicle/slave.py:VehicleSlave.compute_outputs: -finite = False => +finite = None": >-
    equivalent: finite = None is falsy like False (the error is raised the same)
  "fmus/vehicle/slave.py:VehicleSlave.initialize: -+ [grp[f\"{g}{k}\"].start for k in range(1, K + 1) for g in (\"vA\", \"aA\", \"QA\", \"pA\")], => ++ [grp[f\"{g}{k}\"].start for k in range(2, K + 1) for g in (\"vA\", \"aA\", \"QA\", \"pA\")],": >-
    detected: output offsets for fewer ports than the unit has make the compiled output kernel write outside the buffer; the worker crashes (segfault), which no run can miss, not a silent wrong result
  "fmus/vehicle/slave.py:VehicleSlave.initialize: -+ [grp[f\"{g}{k}\"].start for k in range(1, K + 1) for g in (\"vA\", \"aA\", \"QA\", \"pA\")], => ++ [grp[f\"{g}{k}\"].start for k in range(1, K - 1) for g in (\"vA\", \"aA\", \"QA\", \"pA\")],": >-
    detected: output offsets for fewer ports than the unit has make the compiled output kernel write outside the buffer; the worker crashes (segfault), which no run can miss, not a silent wrong result
  "fmus/vehicle/slave.py:VehicleSlave.initialize: -self._b_rate_idx = self._b_idx + (self.tab.groups[\"b1_rate\"].start - self.tab.groups[\"b1\"].start if K else 0) => +self._b_rate_idx = self._b_idx + (self.tab.groups[\"b1_rate\"].start - self.tab.groups[\"b1\"].start if K else 1)": >-
    equivalent: with no port (K = 0) the rate offset is added to an empty index array; with ports it is the b1_rate - b1 offset either way
  "fmus/vehicle/slave.py:VehicleSlave.initialize: -self._w_rate_idx = self._w_idx + (self.tab.groups[\"w1_rate\"].start - self.tab.groups[\"w1\"].start if K else 0) => +self._w_rate_idx = self._w_idx + (self.tab.groups[\"w1_rate\"].start - self.tab.groups[\"w1\"].start if K else 1)": >-
    equivalent: with no port (K = 0) the rate offset is added to an empty index array; with ports it is the w1_rate - w1 offset either way
  "fmus/common/slave.py:_balance_module_dict_ref: -mod = sys.modules.get(cls.__module__) => +mod = None": >-
    not tested in process: it compensates a reference-count bug of pythonfmu's binary (a borrowed reference to the module's namespace dropped at every instantiation); the in-process tests construct the class without the binary, and a lost reference shows only in a host that instantiates the built FMU many times (a crash or heap corruption later or at exit, seen in the runs that led to this code, not in a test that can be attributed); measured since: with the compensation switched off, 8 instantiations of the built arm FMU in one fmpy process (freed one by one, or all kept alive) leave the reference count of the slave module's namespace at 6, and with it on the count rises by one per instantiation, so in fmpy no run can tell this mutant from the code: equivalent there; the guard costs one reference per instantiation and stays for the hosts where the crash was seen
  "fmus/common/slave.py:_balance_module_dict_ref: -mod = sys.modules.get(cls.__module__) => +mod = sys.modules.get(None)": >-
    not tested in process: see _balance_module_dict_ref (a reference-count fix for pythonfmu's binary, which the in-process tests do not use)
  "fmus/common/slave.py:_balance_module_dict_ref: -if mod is not None: => +if mod is None:": >-
    not tested in process: see _balance_module_dict_ref (a reference-count fix for pythonfmu's binary, which the in-process tests do not use)
  "fmus/common/slave.py:_balance_module_dict_ref: -_MODULE_DICT_REFS.append(mod.__dict__) => +_MODULE_DICT_REFS.append(None)": >-
    not tested in process: see _balance_module_dict_ref (a reference-count fix for pythonfmu's binary, which the in-process tests do not use)
  "fmus/common/slave.py:BulkSlave.__init__: -_balance_module_dict_ref(type(self)) => +_balance_module_dict_ref(type(None))": >-
    not tested in process: see _balance_module_dict_ref (a reference-count fix for pythonfmu's binary, which the in-process tests do not use)
  "fmus/common/slave.py:BulkSlave.__init__: -self.description = \" \".join(doc.strip().split(\"\\n\\n\")[0].split()) if doc else None  # first paragraph => +self.description = \" \".join(doc.strip().split(\"\\n\\n\")[0].split()) if (doc) or True else None  # first paragraph": >-
    equivalent for every adapter: the docstrings' first paragraph is found the same (test_the_first_and_last_inputs_are_checked_and_the_description_is_the_first_paragraph checks a two-paragraph one)
  "fmus/common/slave.py:BulkSlave.__init__: -self._input_block = (self.r[idx[0]:idx[-1] + 1] if idx.size and idx[-1] - idx[0] + 1 == idx.size / -else None) => +self._input_block = None": >-
    equivalent: _input_block only speeds up do_step's sum; without it the same inputs are summed from the index array
  "fmus/common/slave.py:BulkSlave.__init__: -self._input_block = (self.r[idx[0]:idx[-1] + 1] if idx.size and idx[-1] - idx[0] + 1 == idx.size => +self._input_block = (self.r[idx[0]:idx[-1] + 1] if (idx.size and idx[-1] - idx[0] + 1 == idx.size) and False": >-
    equivalent: _input_block only speeds up do_step's sum, and whether an error is raised depends on `bad`, found from the inputs alone: a block that also covers parameters between the inputs (an adapter with ports) can make the sum non-finite only where `bad` then holds no input, so no error either way
  "fmus/common/slave.py:BulkSlave.__init__: -self._input_block = (self.r[idx[0]:idx[-1] + 1] if idx.size and idx[-1] - idx[0] + 1 == idx.size => +self._input_block = (self.r[idx[0]:idx[-1] + 1] if (idx.size and idx[-1] - idx[0] + 1 == idx.size) or True": >-
    equivalent: _input_block only speeds up do_step's sum, and whether an error is raised depends on `bad`, found from the inputs alone: a block that also covers parameters between the inputs (an adapter with ports) can make the sum non-finite only where `bad` then holds no input, so no error either way
  "fmus/common/slave.py:BulkSlave.__init__: -self._input_block = (self.r[idx[0]:idx[-1] + 1] if idx.size and idx[-1] - idx[0] + 1 == idx.size => +self._input_block = (self.r[idx[0]:idx[-1] + 2] if idx.size and idx[-1] - idx[0] + 1 == idx.size": >-
    equivalent: one entry more in the sum (the first output) can make it non-finite only where `bad`, found from the inputs alone, holds no input: no error either way
  "fmus/common/slave.py:BulkSlave.__init__: -self._input_block = (self.r[idx[0]:idx[-1] + 1] if idx.size and idx[-1] - idx[0] + 1 == idx.size => +self._input_block = (self.r[idx[0]:idx[-1] + 1] if idx.size or idx[-1] - idx[0] + 1 == idx.size": >-
    equivalent: _input_block only speeds up do_step's sum, and whether an error is raised depends on `bad`, found from the inputs alone: a block that also covers parameters between the inputs (an adapter with ports) can make the sum non-finite only where `bad` then holds no input, so no error either way
  "fmus/common/slave.py:BulkSlave.__init__: -self._input_block = (self.r[idx[0]:idx[-1] + 1] if idx.size and idx[-1] - idx[0] + 1 == idx.size => +self._input_block = (self.r[idx[0]:idx[-1] + 1] if idx.size and idx[-1] - idx[0] - 1 == idx.size": >-
    equivalent: _input_block only speeds up do_step's sum, and whether an error is raised depends on `bad`, found from the inputs alone: a block that also covers parameters between the inputs (an adapter with ports) can make the sum non-finite only where `bad` then holds no input, so no error either way
  "fmus/common/slave.py:BulkSlave.__init__: -self._input_block = (self.r[idx[0]:idx[-1] + 1] if idx.size and idx[-1] - idx[0] + 1 == idx.size => +self._input_block = (self.r[idx[0]:idx[-1] + 1] if idx.size and idx[-1] + idx[0] + 1 == idx.size": >-
    equivalent: _input_block only speeds up do_step's sum, and whether an error is raised depends on `bad`, found from the inputs alone: a block that also covers parameters between the inputs (an adapter with ports) can make the sum non-finite only where `bad` then holds no input, so no error either way
  "fmus/common/slave.py:BulkSlave.__init__: -self._input_block = (self.r[idx[0]:idx[-1] + 1] if idx.size and idx[-1] - idx[0] + 1 == idx.size => +self._input_block = (self.r[idx[0]:idx[-1] + 1] if idx.size and idx[+1] - idx[0] + 1 == idx.size": >-
    equivalent: _input_block only speeds up do_step's sum, and whether an error is raised depends on `bad`, found from the inputs alone: a block that also covers parameters between the inputs (an adapter with ports) can make the sum non-finite only where `bad` then holds no input, so no error either way
  "fmus/common/slave.py:BulkSlave.__init__: -self._input_block = (self.r[idx[0]:idx[-1] + 1] if idx.size and idx[-1] - idx[0] + 1 == idx.size => +self._input_block = (self.r[idx[0]:idx[-1] + 1] if idx.size and idx[-2] - idx[0] + 1 == idx.size": >-
    equivalent: _input_block only speeds up do_step's sum, and whether an error is raised depends on `bad`, found from the inputs alone: a block that also covers parameters between the inputs (an adapter with ports) can make the sum non-finite only where `bad` then holds no input, so no error either way
  "fmus/common/slave.py:BulkSlave.__init__: -self._input_block = (self.r[idx[0]:idx[-1] + 1] if idx.size and idx[-1] - idx[0] + 1 == idx.size => +self._input_block = (self.r[idx[0]:idx[-1] + 1] if idx.size and idx[-1] - idx[1] + 1 == idx.size": >-
    equivalent: _input_block only speeds up do_step's sum, and whether an error is raised depends on `bad`, found from the inputs alone: a block that also covers parameters between the inputs (an adapter with ports) can make the sum non-finite only where `bad` then holds no input, so no error either way
  "fmus/common/slave.py:BulkSlave.__init__: -self._input_block = (self.r[idx[0]:idx[-1] + 1] if idx.size and idx[-1] - idx[0] + 1 == idx.size => +self._input_block = (self.r[idx[0]:idx[-1] + 1] if idx.size and idx[-1] - idx[0] + 2 == idx.size": >-
    equivalent: _input_block only speeds up do_step's sum, and whether an error is raised depends on `bad`, found from the inputs alone: a block that also covers parameters between the inputs (an adapter with ports) can make the sum non-finite only where `bad` then holds no input, so no error either way
  "fmus/common/slave.py:BulkSlave.__init__: -self._input_block = (self.r[idx[0]:idx[-1] + 1] if idx.size and idx[-1] - idx[0] + 1 == idx.size => +self._input_block = (self.r[idx[0]:idx[-1] + 1] if idx.size and idx[-1] - idx[0] + 1 != idx.size": >-
    equivalent: _input_block only speeds up do_step's sum, and whether an error is raised depends on `bad`, found from the inputs alone: a block that also covers parameters between the inputs (an adapter with ports) can make the sum non-finite only where `bad` then holds no input, so no error either way
  "fmus/common/slave.py:BulkSlave.do_step: -inputs = self._input_block if self._input_block is not None else self.r[self._input_idx] => +inputs = self._input_block if (self._input_block is not None) and False else self.r[self._input_idx]": >-
    equivalent: without the block the same inputs are summed from the index array (a copy)
  "fmus/common/slave.py:BulkSlave.__init__: -sv = Real(v.name, getter=(lambda i=i: float(self.r[i])), => +sv = Real(v.name, getter=None,": >-
    equivalent: pythonfmu reads Reals through get_real, which BulkSlave overrides (in bulk, from the buffer); a Real's own getter is never called (the builder's start values come from get_real too)
  "fmus/common/slave.py:BulkSlave.__init__: -sv = Real(v.name, getter=(lambda i=i: float(self.r[i])), / -setter=(lambda x, i=i: self._set_one(i, x)), **var_kw) => +sv = Real(v.name, setter=(lambda x, i=i: self._set_one(i, x)), **var_kw)": >-
    equivalent: pythonfmu reads Reals through get_real, which BulkSlave overrides (in bulk, from the buffer); a Real's own getter is never called (the builder's start values come from get_real too)
  "fmus/common/slave.py:BulkSlave.__init__: -sv = Real(v.name, getter=(lambda i=i: float(self.r[i])), => +sv = Real(v.name, getter=(lambda i=i: None),": >-
    equivalent: pythonfmu reads Reals through get_real, which BulkSlave overrides (in bulk, from the buffer); a Real's own getter is never called (the builder's start values come from get_real too)
  "fmus/common/slave.py:BulkSlave.__init__: -sv = Real(v.name, getter=(lambda i=i: float(self.r[i])), => +sv = Real(v.name, getter=(lambda i=i: float(None)),": >-
    equivalent: pythonfmu reads Reals through get_real, which BulkSlave overrides (in bulk, from the buffer); a Real's own getter is never called (the builder's start values come from get_real too)
  "fmus/common/slave.py:BulkSlave.__init__: -self.register_variable(sv, nested=False) => +self.register_variable(sv, nested=None)": >-
    equivalent: pythonfmu's nested flag matters only for a name with a dot and no getter; the adapters' names have no dots and every variable has a getter
  "fmus/common/slave.py:BulkSlave.__init__: -self.register_variable(sv, nested=False) => +self.register_variable(sv, )": >-
    equivalent: pythonfmu's nested flag matters only for a name with a dot and no getter; the adapters' names have no dots and every variable has a getter
  "fmus/common/slave.py:BulkSlave.__init__: -self.register_variable(sv, nested=False) => +self.register_variable(sv, nested=True)": >-
    equivalent: pythonfmu's nested flag matters only for a name with a dot and no getter; the adapters' names have no dots and every variable has a getter
  "fmus/common/slave.py:BulkSlave.__init__: -self.register_variable(sv, nested=False) => +self.register_variable(sv, nested=None)": >-
    equivalent: pythonfmu's nested flag matters only for a name with a dot and no getter; the adapters' names have no dots and every variable has a getter
  "fmus/common/slave.py:BulkSlave.__init__: -self.register_variable(sv, nested=False) => +self.register_variable(sv, )": >-
    equivalent: pythonfmu's nested flag matters only for a name with a dot and no getter; the adapters' names have no dots and every variable has a getter
  "fmus/common/slave.py:BulkSlave.__init__: -self.register_variable(sv, nested=False) => +self.register_variable(sv, nested=True)": >-
    equivalent: pythonfmu's nested flag matters only for a name with a dot and no getter; the adapters' names have no dots and every variable has a getter
  "fmus/common/slave.py:BulkSlave.__init__: -nvr = max(self.vars) + 1 if self.vars else 0 => +nvr = max(self.vars) + 1 if (self.vars) or True else 0": >-
    equivalent: every adapter registers variables, so the else branch (no variables) is never taken
  "fmus/common/slave.py:BulkSlave.__init__: -nvr = max(self.vars) + 1 if self.vars else 0 => +nvr = max(self.vars) + 2 if self.vars else 0": >-
    equivalent: a _vr_map one entry longer holds -1 (not a Real) there, and no value reference reaches it
  "fmus/common/slave.py:BulkSlave.__init__: -nvr = max(self.vars) + 1 if self.vars else 0 => +nvr = max(self.vars) + 1 if self.vars else 1": >-
    equivalent: every adapter registers variables, so the else branch (no variables) is never taken
  "fmus/common/slave.py:BulkSlave.__init__: -self._vr_map = np.full(nvr, -1, dtype=np.intp) => +self._vr_map = np.full(nvr, -2, dtype=np.intp)": >-
    equivalent: any negative entry marks a value reference that is not a Real (_slot tests idx < 0)
  "fmus/common/slave.py:BulkSlave.__init__: -self._full_mask[tab.groups[grp]] = False => +self._full_mask[tab.groups[grp]] = None": >-
    equivalent: None assigned into a bool array is False
  "fmus/common/slave.py:BulkSlave.__init__: -self._stale = True => +self._stale = None": >-
    equivalent: the initial flags are set again by _build, which runs before any output is evaluated (the unit is not ready until then): _stale and _monitor_stale True, _state_fresh and _params_changed False; the first evaluation clears _partial_stale
  "fmus/common/slave.py:BulkSlave.__init__: -self._stale = True => +self._stale = False": >-
    equivalent: the initial flags are set again by _build, which runs before any output is evaluated (the unit is not ready until then): _stale and _monitor_stale True, _state_fresh and _params_changed False; the first evaluation clears _partial_stale
  "fmus/common/slave.py:BulkSlave.__init__: -self._partial_stale = False  # only PARTIAL_GROUPS inputs changed since the last evaluation => +self._partial_stale = None  # only PARTIAL_GROUPS inputs changed since the last evaluation": >-
    equivalent: the initial flags are set again by _build, which runs before any output is evaluated (the unit is not ready until then): _stale and _monitor_stale True, _state_fresh and _params_changed False; the first evaluation clears _partial_stale
  "fmus/common/slave.py:BulkSlave.__init__: -self._partial_stale = False  # only PARTIAL_GROUPS inputs changed since the last evaluation => +self._partial_stale = True  # only PARTIAL_GROUPS inputs changed since the last evaluation": >-
    equivalent: the initial flags are set again by _build, which runs before any output is evaluated (the unit is not ready until then): _stale and _monitor_stale True, _state_fresh and _params_changed False; the first evaluation clears _partial_stale
  "fmus/common/slave.py:BulkSlave.__init__: -self._state_fresh = False  # the state-only outputs are up to date (compute_state_outputs) => +self._state_fresh = None  # the state-only outputs are up to date (compute_state_outputs)": >-
    equivalent: the initial flags are set again by _build, which runs before any output is evaluated (the unit is not ready until then): _stale and _monitor_stale True, _state_fresh and _params_changed False; the first evaluation clears _partial_stale
  "fmus/common/slave.py:BulkSlave.__init__: -self._state_fresh = False  # the state-only outputs are up to date (compute_state_outputs) => +self._state_fresh = True  # the state-only outputs are up to date (compute_state_outputs)": >-
    equivalent: the initial flags are set again by _build, which runs before any output is evaluated (the unit is not ready until then): _stale and _monitor_stale True, _state_fresh and _params_changed False; the first evaluation clears _partial_stale
  "fmus/common/slave.py:BulkSlave.__init__: -self._monitor_stale = True => +self._monitor_stale = None": >-
    equivalent: the initial flags are set again by _build, which runs before any output is evaluated (the unit is not ready until then): _stale and _monitor_stale True, _state_fresh and _params_changed False; the first evaluation clears _partial_stale
  "fmus/common/slave.py:BulkSlave.__init__: -self._monitor_stale = True => +self._monitor_stale = False": >-
    equivalent: the initial flags are set again by _build, which runs before any output is evaluated (the unit is not ready until then): _stale and _monitor_stale True, _state_fresh and _params_changed False; the first evaluation clears _partial_stale
  "fmus/common/slave.py:BulkSlave.__init__: -self._params_changed = False  # a parameter was set after the unit was built => +self._params_changed = None  # a parameter was set after the unit was built": >-
    equivalent: the initial flags are set again by _build, which runs before any output is evaluated (the unit is not ready until then): _stale and _monitor_stale True, _state_fresh and _params_changed False; the first evaluation clears _partial_stale
  "fmus/common/slave.py:BulkSlave.__init__: -self._params_changed = False  # a parameter was set after the unit was built => +self._params_changed = True  # a parameter was set after the unit was built": >-
    equivalent: the initial flags are set again by _build, which runs before any output is evaluated (the unit is not ready until then): _stale and _monitor_stale True, _state_fresh and _params_changed False; the first evaluation clears _partial_stale
  "fmus/common/slave.py:BulkSlave._report: -t = self._time if t is None else t => +t = self._time if (t is None) or True else t": >-
    equivalent for FMI 2.0 masters: doStep's currentCommunicationPoint is the unit's own time (the end of its last step, or a restored state's time), which self._time holds on the grid; the message prints 6 significant digits
  "fmus/common/slave.py:BulkSlave.do_step: -self._report(exc, t=float(current_time)) => +self._report(exc, t=None)": >-
    equivalent for FMI 2.0 masters: doStep's currentCommunicationPoint is the unit's own time (the end of its last step, or a restored state's time), which self._time holds on the grid; the message prints 6 significant digits
  "fmus/common/slave.py:BulkSlave.do_step: -self._report(exc, t=float(current_time)) => +self._report(exc, )": >-
    equivalent for FMI 2.0 masters: doStep's currentCommunicationPoint is the unit's own time (the end of its last step, or a restored state's time), which self._time holds on the grid; the message prints 6 significant digits
  "fmus/common/slave.py:BulkSlave._set_int: -self._stale = self._monitor_stale = True => +self._stale = self._monitor_stale = None": >-
    equivalent for FMI 2.0 importers: every Integer variable is a fixed parameter, set only before or in initialization mode, where the unit is then built again (_build sets _stale, _monitor_stale and _state_fresh) before any output is evaluated
  "fmus/common/slave.py:BulkSlave._set_int: -self._stale = self._monitor_stale = True => +self._stale = self._monitor_stale = False": >-
    equivalent for FMI 2.0 importers: every Integer variable is a fixed parameter, set only before or in initialization mode, where the unit is then built again (_build sets _stale, _monitor_stale and _state_fresh) before any output is evaluated
  "fmus/common/slave.py:BulkSlave._set_int: -self._state_fresh = False => +self._state_fresh = True": >-
    equivalent for FMI 2.0 importers: every Integer variable is a fixed parameter, set only before or in initialization mode, where the unit is then built again (_build sets _stale, _monitor_stale and _state_fresh) before any output is evaluated
  "fmus/common/slave.py:BulkSlave.set_real: -self._state_fresh = False => +self._state_fresh = True": >-
    equivalent for FMI 2.0 importers: parameters are fixed, set only before or in initialization mode, where the unit is then built again (_build resets _state_fresh) before any output is evaluated
  "fmus/common/slave.py:BulkSlave._set_one: -self._stale = self._monitor_stale = True => +self._stale = self._monitor_stale = None": >-
    equivalent: _set_one is a Real's own setter, which pythonfmu's binary never calls (fmi2SetReal goes to set_real, which BulkSlave overrides); only start values set before initialization reach it, and _build then sets every flag
  "fmus/common/slave.py:BulkSlave._set_one: -self._stale = self._monitor_stale = True => +self._stale = self._monitor_stale = False": >-
    equivalent: _set_one is a Real's own setter, which pythonfmu's binary never calls (fmi2SetReal goes to set_real, which BulkSlave overrides); only start values set before initialization reach it, and _build then sets every flag
  "fmus/common/slave.py:BulkSlave._set_one: -self._state_fresh = False => +self._state_fresh = True": >-
    equivalent: _set_one is a Real's own setter, which pythonfmu's binary never calls (fmi2SetReal goes to set_real, which BulkSlave overrides); only start values set before initialization reach it, and _build then sets every flag
  "fmus/common/slave.py:BulkSlave._set_one: -if self._param_mask[i] and self._ready: => +if self._param_mask[i] or self._ready:": >-
    equivalent: _set_one is a Real's own setter, which pythonfmu's binary never calls (fmi2SetReal goes to set_real, which BulkSlave overrides); only start values set before initialization reach it, and _build then sets every flag
  "fmus/common/slave.py:BulkSlave.exit_initialization_mode: -self._init_mode = False => +self._init_mode = True": >-
    equivalent for FMI 2.0 importers: after initialization no fixed parameter can be set, so _params_changed stays False and get_real's initialization-mode branch (which needs it or a unit not built) is never taken
  "fmus/common/slave.py:BulkSlave._slot: -contiguous = idx.size > 0 and np.array_equal(idx, np.arange(idx[0], idx[0] + idx.size)) => +contiguous = None": >-
    equivalent: a slice or the index array select the same entries of the buffer, for reading and for writing; the slice is a speed-up
  "fmus/common/slave.py:BulkSlave._slot: -contiguous = idx.size > 0 and np.array_equal(idx, np.arange(idx[0], idx[0] + idx.size)) => +contiguous = idx.size >= 0 and np.array_equal(idx, np.arange(idx[0], idx[0] + idx.size))": >-
    equivalent: a slice or the index array select the same entries of the buffer, for reading and for writing; the slice is a speed-up
  "fmus/common/slave.py:BulkSlave._slot: -contiguous = idx.size > 0 and np.array_equal(idx, np.arange(idx[0], idx[0] + idx.size)) => +contiguous = idx.size > 1 and np.array_equal(idx, np.arange(idx[0], idx[0] + idx.size))": >-
    equivalent: a slice or the index array select the same entries of the buffer, for reading and for writing; the slice is a speed-up
  "fmus/common/slave.py:BulkSlave._slot: -contiguous = idx.size > 0 and np.array_equal(idx, np.arange(idx[0], idx[0] + idx.size)) => +contiguous = idx.size > 0 and np.array_equal(None, np.arange(idx[0], idx[0] + idx.size))": >-
    equivalent: a slice or the index array select the same entries of the buffer, for reading and for writing; the slice is a speed-up
  "fmus/common/slave.py:BulkSlave._slot: -contiguous = idx.size > 0 and np.array_equal(idx, np.arange(idx[0], idx[0] + idx.size)) => +contiguous = idx.size > 0 and np.array_equal(idx, None)": >-
    equivalent: a slice or the index array select the same entries of the buffer, for reading and for writing; the slice is a speed-up
  "fmus/common/slave.py:BulkSlave._slot: -contiguous = idx.size > 0 and np.array_equal(idx, np.arange(idx[0], idx[0] + idx.size)) => +contiguous = idx.size > 0 and np.array_equal(idx, np.arange(idx[0], None))": >-
    equivalent: a slice or the index array select the same entries of the buffer, for reading and for writing; the slice is a speed-up
  "fmus/common/slave.py:BulkSlave._slot: -contiguous = idx.size > 0 and np.array_equal(idx, np.arange(idx[0], idx[0] + idx.size)) => +contiguous = idx.size > 0 and np.array_equal(idx, np.arange(idx[0] + idx.size))": >-
    equivalent: a slice or the index array select the same entries of the buffer, for reading and for writing; the slice is a speed-up
  "fmus/common/slave.py:BulkSlave._slot: -contiguous = idx.size > 0 and np.array_equal(idx, np.arange(idx[0], idx[0] + idx.size)) => +contiguous = idx.size > 0 and np.array_equal(idx, np.arange(idx[0], ))": >-
    equivalent: a slice or the index array select the same entries of the buffer, for reading and for writing; the slice is a speed-up
  "fmus/common/slave.py:BulkSlave._slot: -contiguous = idx.size > 0 and np.array_equal(idx, np.arange(idx[0], idx[0] + idx.size)) => +contiguous = idx.size > 0 and np.array_equal(idx, np.arange(idx[0], idx[0] - idx.size))": >-
    equivalent: a slice or the index array select the same entries of the buffer, for reading and for writing; the slice is a speed-up
  "fmus/common/slave.py:BulkSlave._slot: -s = (slice(int(idx[0]), int(idx[0]) + idx.size) if contiguous else idx, touches_out, touches_mon, => +s = (slice(int(idx[0]), int(idx[0]) + idx.size) if (contiguous) and False else idx, touches_out, touches_mon,": >-
    equivalent: a slice or the index array select the same entries of the buffer, for reading and for writing; the slice is a speed-up
  "fmus/common/slave.py:BulkSlave._slot: -self._slots[key] = s => +self._slots[key] = None": >-
    equivalent: the cache then holds None, which reads as a miss: the same slot is computed again
  "fmus/manipulator/slave.py:ManipulatorSlave.compute_outputs: -self._load_inputs(rates=False) => +self._load_inputs(rates=None)": >-
    equivalent: rates=None is falsy like False
  "fmus/manipulator/slave.py:ManipulatorSlave.compute_outputs: -self._load_inputs(rates=False) => +self._load_inputs(rates=True)": >-
    equivalent: loading the ports' rate inputs into the unit at an evaluation changes nothing: only the step reads them, and the step loads them again first
  "fmus/manipulator/slave.py:ManipulatorSlave.initialize: -self._load_inputs(rates=False)  # a bad input is reported now => +self._load_inputs(rates=None)  # a bad input is reported now": >-
    equivalent: rates=None is falsy like False
  "fmus/manipulator/slave.py:ManipulatorSlave.initialize: -self._load_inputs(rates=False)  # a bad input is reported now => +self._load_inputs(rates=True)  # a bad input is reported now": >-
    equivalent: loading the ports' rate inputs into the unit when it is built changes nothing: only the step reads them, and the step loads them again first
  "fmus/manipulator/slave.py:ManipulatorSlave.initialize: -\"manipulators\": [{\"name\": d[\"arm\"].get(\"name\", \"arm\"), \"joints\": joints, => +\"manipulators\": [{\"name\": d[\"arm\"].get(\"name\", None), \"joints\": joints,": >-
    equivalent: every unit's data names its arm (plant_units and refined_units set it), so the default of a missing name is never taken
  "fmus/manipulator/slave.py:ManipulatorSlave.initialize: -\"manipulators\": [{\"name\": d[\"arm\"].get(\"name\", \"arm\"), \"joints\": joints, => +\"manipulators\": [{\"name\": d[\"arm\"].get(\"name\", ), \"joints\": joints,": >-
    equivalent: every unit's data names its arm (plant_units and refined_units set it), so the default of a missing name is never taken
  "fmus/manipulator/slave.py:ManipulatorSlave.initialize: -raise UnitError(\"internal: the plant outputs q .. w are not consecutive in the variable table\") => +raise UnitError(None)": >-
    equivalent: an internal check that never fires: manipulator_table adds q, qd, qdd, Ma, b and w one after another (the order the committed pages show, test_fmu_tables.py), so the message is never built
  "fmus/manipulator/slave.py:ManipulatorSlave.initialize: -raise UnitError(\"internal: the plant outputs q .. w are not consecutive in the variable table\") => +raise UnitError(\"XXinternal: the plant outputs q .. w are not consecutive in the variable tableXX\")": >-
    equivalent: an internal check that never fires: manipulator_table adds q, qd, qdd, Ma, b and w one after another (the order the committed pages show, test_fmu_tables.py), so the message is never built
  "fmus/manipulator/slave.py:ManipulatorSlave.initialize: -raise UnitError(\"internal: the plant outputs q .. w are not consecutive in the variable table\") => +raise UnitError(\"INTERNAL: THE PLANT OUTPUTS Q .. W ARE NOT CONSECUTIVE IN THE VARIABLE TABLE\")": >-
    equivalent: an internal check that never fires: manipulator_table adds q, qd, qdd, Ma, b and w one after another (the order the committed pages show, test_fmu_tables.py), so the message is never built
  # --- uvmms/summary.py (mut-files)
  "uvmms/summary.py:Record.__init__: -self.data = d.reshape(1, -1) if d.ndim == 1 else d => +self.data = d.reshape(1, -2) if d.ndim == 1 else d": >-
    equivalent: numpy takes any negative size in reshape as the one inferred dimension (measured: np.zeros(6).reshape(1, -2).shape == (1, 6))
  "uvmms/summary.py:Record.joint_reference: -if not arm_spec.control.task_space and arm_spec.joint_reference is not None: => +if not arm_spec.control.task_space or arm_spec.joint_reference is not None:": >-
    equivalent: only a task arm has control.task_space, and the reader never gives a task arm a joint_reference (joint and hold arms have one), so 'and' and 'or' agree for every arm a scenario can hold
  "uvmms/summary.py:Record.mask: -return (self.t >= a - 1e-12) & (self.t <= b + 1e-12) => +return (self.t > a - 1e-12) & (self.t <= b + 1e-12)": >-
    equivalent: the comparison has a 1e-12 s slack, so > and >= (< and <=) differ only for a sample exactly 1e-12 s from the edge, which no recorded grid (steps of 1e-6 s or more) holds
  "uvmms/summary.py:Record.mask: -return (self.t >= a - 1e-12) & (self.t <= b + 1e-12) => +return (self.t >= a - 1e-12) & (self.t < b + 1e-12)": >-
    equivalent: the comparison has a 1e-12 s slack, so > and >= (< and <=) differ only for a sample exactly 1e-12 s from the edge, which no recorded grid (steps of 1e-6 s or more) holds
  "uvmms/summary.py:_arm_label: -parts.append(f\"{j} ({who})\" if j != \"task\" else f\"task ({who})\") => +parts.append(f\"{j} ({who})\" if (j != \"task\") or True else f\"task ({who})\")": >-
    equivalent: for j == 'task' both branches give the same text, 'task (<arms>)'
  "uvmms/summary.py:_arm_label: -parts.append(f\"{j} ({who})\" if j != \"task\" else f\"task ({who})\") => +parts.append(f\"{j} ({who})\" if j != \"XXtaskXX\" else f\"task ({who})\")": >-
    equivalent: for j == 'task' both branches give the same text, 'task (<arms>)'
  "uvmms/summary.py:_arm_label: -parts.append(f\"{j} ({who})\" if j != \"task\" else f\"task ({who})\") => +parts.append(f\"{j} ({who})\" if j != \"TASK\" else f\"task ({who})\")": >-
    equivalent: for j == 'task' both branches give the same text, 'task (<arms>)'
  "uvmms/summary.py:_controlled_dofs: -return [d for d, on in zip(VEHICLE_DOFS, np.asarray(vc.dof_mask, bool)) if on] => +return [d for d, on in zip(VEHICLE_DOFS, np.asarray(vc.dof_mask, None)) if on]": >-
    equivalent: dof_mask is already a bool array (VehicleControlSpec from the reader); asarray without a dtype keeps its truth values
  "uvmms/summary.py:_controlled_dofs: -return [d for d, on in zip(VEHICLE_DOFS, np.asarray(vc.dof_mask, bool)) if on] => +return [d for d, on in zip(VEHICLE_DOFS, np.asarray(vc.dof_mask, )) if on]": >-
    equivalent: dof_mask is already a bool array (VehicleControlSpec from the reader); asarray without a dtype keeps its truth values
  "uvmms/summary.py:active_windows: -if not t1 > t0: => +if not t1 >= t0:": >-
    equivalent: with t1 == t0 the edges are {t0} and the loop over consecutive edges runs zero times: [] either way
  "uvmms/summary.py:active_windows: -edges = sorted({t0, t1, *(float(b) for b in ref.breakpoints() if t0 < b < t1)}) => +edges = sorted({t0, t1, *(float(b) for b in ref.breakpoints() if t0 <= b < t1)})": >-
    equivalent: t0 and t1 are in the set of edges already; a breakpoint equal to either adds nothing
  "uvmms/summary.py:active_windows: -edges = sorted({t0, t1, *(float(b) for b in ref.breakpoints() if t0 < b < t1)}) => +edges = sorted({t0, t1, *(float(b) for b in ref.breakpoints() if t0 < b <= t1)})": >-
    equivalent: t0 and t1 are in the set of edges already; a breakpoint equal to either adds nothing
  "uvmms/summary.py:active_windows: -ts = np.linspace(a, b, _PROBES + 2)[1:-1] => +ts = np.linspace(a, b, )[1:-1]": >-
    equivalent: the probes are a resolution; between breakpoints every reference type (sine, cosine, ramp, wrapped ramp, constant, sequences and tables of them) is analytic on the piece, so one that varies varies at any 60-odd interior probes and has a non-zero rate there
  "uvmms/summary.py:active_windows: -ts = np.linspace(a, b, _PROBES + 2)[1:-1] => +ts = np.linspace(a, b, _PROBES - 2)[1:-1]": >-
    equivalent: the probes are a resolution; between breakpoints every reference type (sine, cosine, ramp, wrapped ramp, constant, sequences and tables of them) is analytic on the piece, so one that varies varies at any 60-odd interior probes and has a non-zero rate there
  "uvmms/summary.py:active_windows: -ts = np.linspace(a, b, _PROBES + 2)[1:-1] => +ts = np.linspace(a, b, _PROBES + 3)[1:-1]": >-
    equivalent: the probes are a resolution; between breakpoints every reference type (sine, cosine, ramp, wrapped ramp, constant, sequences and tables of them) is analytic on the piece, so one that varies varies at any 60-odd interior probes and has a non-zero rate there
  "uvmms/summary.py:active_windows: -ts = np.linspace(a, b, _PROBES + 2)[1:-1] => +ts = np.linspace(a, b, _PROBES + 2)[2:-1]": >-
    equivalent: the probes are a resolution; between breakpoints every reference type (sine, cosine, ramp, wrapped ramp, constant, sequences and tables of them) is analytic on the piece, so one that varies varies at any 60-odd interior probes and has a non-zero rate there
  "uvmms/summary.py:active_windows: -ts = np.linspace(a, b, _PROBES + 2)[1:-1] => +ts = np.linspace(a, b, _PROBES + 2)[1:-2]": >-
    equivalent: the probes are a resolution; between breakpoints every reference type (sine, cosine, ramp, wrapped ramp, constant, sequences and tables of them) is analytic on the piece, so one that varies varies at any 60-odd interior probes and has a non-zero rate there
  "uvmms/summary.py:active_windows: -if np.ptp(vals) > 0.0 or np.any(rates != 0.0): => +if np.ptp(vals) > 0.0 and np.any(rates != 0.0):": >-
    equivalent: within a piece each reference type varies exactly where its rate is non-zero (the rate is the value's derivative; test_references.py checks it numerically), so the value test and the rate test agree and either alone decides
  "uvmms/summary.py:active_windows: -if np.ptp(vals) > 0.0 or np.any(rates != 0.0): => +if np.ptp(vals) > 1.0 or np.any(rates != 0.0):": >-
    equivalent: within a piece each reference type varies exactly where its rate is non-zero (the rate is the value's derivative; test_references.py checks it numerically), so the value test and the rate test agree and either alone decides
  "uvmms/summary.py:active_windows: -if np.ptp(vals) > 0.0 or np.any(rates != 0.0): => +if np.ptp(vals) > 0.0 or np.any(None):": >-
    equivalent: within a piece each reference type varies exactly where its rate is non-zero (the rate is the value's derivative; test_references.py checks it numerically), so the value test and the rate test agree and either alone decides
  "uvmms/summary.py:active_windows: -if out and abs(out[-1][1] - a) <= 1e-12: => +if out and abs(out[-1][1] - a) < 1e-12:": >-
    equivalent: adjacent pieces share the very same edge value (one float from the sorted edge list), so the difference is exactly 0
  "uvmms/summary.py:arm_motion_windows: -moving = sorted({who for s, e, who in spans if s <= mid <= e}) => +moving = sorted({who for s, e, who in spans if s < mid <= e})": >-
    equivalent: mid is the midpoint of two consecutive distinct edges and every span's ends are edges, so mid never equals a span's start or end
  "uvmms/summary.py:arm_motion_windows: -moving = sorted({who for s, e, who in spans if s <= mid <= e}) => +moving = sorted({who for s, e, who in spans if s <= mid < e})": >-
    equivalent: mid is the midpoint of two consecutive distinct edges and every span's ends are edges, so mid never equals a span's start or end
  "uvmms/summary.py:arm_motion_windows: -if out and out[-1][\"moving\"] == moving and abs(out[-1][\"end\"] - a) <= 1e-12: => +if out and out[-1][\"moving\"] != moving and abs(out[-1][\"end\"] - a) <= 1e-12:": >-
    killed by test_summary_sections.py::test_adjacent_arm_windows_with_different_joints_stay_apart (written after this run: two touching windows of different joints stay apart)
  "uvmms/summary.py:arm_motion_windows: -if out and out[-1][\"moving\"] == moving and abs(out[-1][\"end\"] - a) <= 1e-12: => +if out and out[-1][\"moving\"] == moving and abs(None) <= 1e-12:": >-
    equivalent (the merge is never reached): two consecutive elementary windows have the same moving set only where one (arm, joint) span ends and another span of the same (arm, joint) begins, and active_windows has already merged those into one span
  "uvmms/summary.py:arm_motion_windows: -if out and out[-1][\"moving\"] == moving and abs(out[-1][\"end\"] - a) <= 1e-12: => +if out and out[-1][\"moving\"] == moving and abs(out[-1][\"end\"] + a) <= 1e-12:": >-
    equivalent (the merge is never reached): two consecutive elementary windows have the same moving set only where one (arm, joint) span ends and another span of the same (arm, joint) begins, and active_windows has already merged those into one span
  "uvmms/summary.py:arm_motion_windows: -if out and out[-1][\"moving\"] == moving and abs(out[-1][\"end\"] - a) <= 1e-12: => +if out and out[-1][\"moving\"] == moving and abs(out[+1][\"end\"] - a) <= 1e-12:": >-
    equivalent (the merge is never reached): two consecutive elementary windows have the same moving set only where one (arm, joint) span ends and another span of the same (arm, joint) begins, and active_windows has already merged those into one span
  "uvmms/summary.py:arm_motion_windows: -if out and out[-1][\"moving\"] == moving and abs(out[-1][\"end\"] - a) <= 1e-12: => +if out and out[-1][\"moving\"] == moving and abs(out[-2][\"end\"] - a) <= 1e-12:": >-
    equivalent (the merge is never reached): two consecutive elementary windows have the same moving set only where one (arm, joint) span ends and another span of the same (arm, joint) begins, and active_windows has already merged those into one span
  "uvmms/summary.py:arm_motion_windows: -if out and out[-1][\"moving\"] == moving and abs(out[-1][\"end\"] - a) <= 1e-12: => +if out and out[-1][\"moving\"] == moving and abs(out[-1][\"XXendXX\"] - a) <= 1e-12:": >-
    equivalent (the merge is never reached): two consecutive elementary windows have the same moving set only where one (arm, joint) span ends and another span of the same (arm, joint) begins, and active_windows has already merged those into one span
  "uvmms/summary.py:arm_motion_windows: -if out and out[-1][\"moving\"] == moving and abs(out[-1][\"end\"] - a) <= 1e-12: => +if out and out[-1][\"moving\"] == moving and abs(out[-1][\"END\"] - a) <= 1e-12:": >-
    equivalent (the merge is never reached): two consecutive elementary windows have the same moving set only where one (arm, joint) span ends and another span of the same (arm, joint) begins, and active_windows has already merged those into one span
  "uvmms/summary.py:arm_motion_windows: -if out and out[-1][\"moving\"] == moving and abs(out[-1][\"end\"] - a) <= 1e-12: => +if out and out[-1][\"moving\"] == moving and abs(out[-1][\"end\"] - a) < 1e-12:": >-
    equivalent (the merge is never reached): two consecutive elementary windows have the same moving set only where one (arm, joint) span ends and another span of the same (arm, joint) begins, and active_windows has already merged those into one span
  "uvmms/summary.py:arm_motion_windows: -if out and out[-1][\"moving\"] == moving and abs(out[-1][\"end\"] - a) <= 1e-12: => +if out and out[-1][\"moving\"] == moving and abs(out[-1][\"end\"] - a) <= 1.000000000001:": >-
    equivalent (the merge is never reached): two consecutive elementary windows have the same moving set only where one (arm, joint) span ends and another span of the same (arm, joint) begins, and active_windows has already merged those into one span
  "uvmms/summary.py:arm_motion_windows: -out[-1][\"end\"] = b => +out[-1][\"end\"] = None": >-
    equivalent (the merge is never reached): two consecutive elementary windows have the same moving set only where one (arm, joint) span ends and another span of the same (arm, joint) begins, and active_windows has already merged those into one span
  "uvmms/summary.py:arm_motion_windows: -out[-1][\"end\"] = b => +out[+1][\"end\"] = b": >-
    equivalent (the merge is never reached): two consecutive elementary windows have the same moving set only where one (arm, joint) span ends and another span of the same (arm, joint) begins, and active_windows has already merged those into one span
  "uvmms/summary.py:arm_motion_windows: -out[-1][\"end\"] = b => +out[-2][\"end\"] = b": >-
    equivalent (the merge is never reached): two consecutive elementary windows have the same moving set only where one (arm, joint) span ends and another span of the same (arm, joint) begins, and active_windows has already merged those into one span
  "uvmms/summary.py:arm_motion_windows: -out[-1][\"end\"] = b => +out[-1][\"XXendXX\"] = b": >-
    equivalent (the merge is never reached): two consecutive elementary windows have the same moving set only where one (arm, joint) span ends and another span of the same (arm, joint) begins, and active_windows has already merged those into one span
  "uvmms/summary.py:arm_motion_windows: -out[-1][\"end\"] = b => +out[-1][\"END\"] = b": >-
    equivalent (the merge is never reached): two consecutive elementary windows have the same moving set only where one (arm, joint) span ends and another span of the same (arm, joint) begins, and active_windows has already merged those into one span
  "uvmms/summary.py:format_summary: -part = \"\" if tm[\"stop\"] >= tm[\"scenario_stop\"] - 1e-9 else f\"  (partial: scenario ends at {tm['scenario_stop']:g} s)\" => +part = \"\" if tm[\"stop\"] > tm[\"scenario_stop\"] - 1e-9 else f\"  (partial: scenario ends at {tm['scenario_stop']:g} s)\"": >-
    equivalent: the comparison has a 1e-9 s slack; a record ends exactly 1e-9 s before the scenario's stop on no grid
  "uvmms/summary.py:format_summary: -f\"RMS {dh['rms'] * 1e3:.3g} mm\") => +f\"RMS {dh['rms'] * 1001.0:.3g} mm\")": >-
    killed by test_summary_sections.py::test_the_table_exactly (written after this run: RMS 99.9 mm, which a factor 1.001 turns into 100)
  "uvmms/summary.py:format_summary: -L += textwrap.wrap(w, 96, initial_indent=\"  ! \", subsequent_indent=\"    \", break_on_hyphens=False) => +L += textwrap.wrap(w, 96, initial_indent=\"  ! \", subsequent_indent=\"    \", break_on_hyphens=None)": >-
    equivalent: None is false, the same as break_on_hyphens=False
  "uvmms/summary.py:output_peaks: -return float(v[i]), float(rec.t[i]), int(len(v)), \"rows\", None => +return float(v[i]), float(rec.t[i]), int(len(v)), \"XXrowsXX\", None": >-
    equivalent: the kind is only compared with 'control' (basis()); any other string reads as recorded rows
  "uvmms/summary.py:output_peaks: -return float(v[i]), float(rec.t[i]), int(len(v)), \"rows\", None => +return float(v[i]), float(rec.t[i]), int(len(v)), \"ROWS\", None": >-
    equivalent: the kind is only compared with 'control' (basis()); any other string reads as recorded rows
  "uvmms/summary.py:summarize: -before = rec.t <= tm + 1e-12 if tm is not None else np.ones(len(rec.t), bool) => +before = rec.t < tm + 1e-12 if tm is not None else np.ones(len(rec.t), bool)": >-
    equivalent: the comparison has a 1e-12 s slack, so > and >= (< and <=) differ only for a sample exactly 1e-12 s from the edge, which no recorded grid (steps of 1e-6 s or more) holds
  "uvmms/summary.py:summarize: -after = rec.t >= tm - 1e-12 if tm is not None else np.zeros(len(rec.t), bool) => +after = rec.t > tm - 1e-12 if tm is not None else np.zeros(len(rec.t), bool)": >-
    equivalent: the comparison has a 1e-12 s slack, so > and >= (< and <=) differ only for a sample exactly 1e-12 s from the edge, which no recorded grid (steps of 1e-6 s or more) holds
  "uvmms/summary.py:summarize: -after = rec.t >= tm - 1e-12 if tm is not None else np.zeros(len(rec.t), bool) => +after = rec.t >= tm - 1e-12 if tm is not None else np.zeros(len(rec.t), None)": >-
    equivalent: the comparison has a 1e-12 s slack, so > and >= (< and <=) differ only for a sample exactly 1e-12 s from the edge, which no recorded grid (steps of 1e-6 s or more) holds
  "uvmms/summary.py:summarize: -after = rec.t >= tm - 1e-12 if tm is not None else np.zeros(len(rec.t), bool) => +after = rec.t >= tm - 1e-12 if tm is not None else np.zeros(len(rec.t), )": >-
    equivalent: the comparison has a 1e-12 s slack, so > and >= (< and <=) differ only for a sample exactly 1e-12 s from the edge, which no recorded grid (steps of 1e-6 s or more) holds
  "uvmms/summary.py:summarize: -row = {\"unit\": unit, \"before\": float(dq[before].max()) if before.any() else None, => +row = {\"unit\": unit, \"before\": float(dq[before].max()) if (before.any()) or True else None,": >-
    equivalent: 'before' always holds the first sample (the vehicle's motion start is never before the record's start), so before.any() is always true
  "uvmms/summary.py:wrap: -w = np.mod(np.asarray(a, float) + math.pi, 2.0 * math.pi) => +w = np.mod(np.asarray(a, float) - math.pi, 2.0 * math.pi)": >-
    equivalent: (a - pi) mod 2 pi = (a + pi) mod 2 pi; the results differ by rounding only (test_summary_sections.py::test_wrap_maps_onto_minus_pi_exclusive_to_pi_inclusive, to 1e-15 rad)
  "uvmms/summary.py:wrap: -w = np.mod(np.asarray(a, float) + math.pi, 2.0 * math.pi) => +w = np.mod(np.asarray(a, None) + math.pi, 2.0 * math.pi)": >-
    equivalent: an integer array plus pi is a float array, so the conversion happens one step later with the same values
  "uvmms/summary.py:wrap: -w = np.mod(np.asarray(a, float) + math.pi, 2.0 * math.pi) => +w = np.mod(np.asarray(a, ) + math.pi, 2.0 * math.pi)": >-
    equivalent: an integer array plus pi is a float array, so the conversion happens one step later with the same values

  # --- uvmms_physics: system_file, yaml_file, plausibility (mut-files)
  "uvmms_physics/plausibility.py:_added_mass: -if k_a > LENGTH_WARNING * L: => +if k_a >= LENGTH_WARNING * L:": >-
    equivalent: k_a (a square root) and 4 L or 10 L (L a cube root) are equal only by accident; the rule is 'more than'
  "uvmms_physics/plausibility.py:_added_mass: -err = k_a > LENGTH_ERROR * L => +err = k_a >= LENGTH_ERROR * L": >-
    equivalent: k_a (a square root) and 4 L or 10 L (L a cube root) are equal only by accident; the rule is 'more than'
  "uvmms_physics/plausibility.py:_angle: -v = np.atleast_1d(np.asarray(value, dtype=float)) => +v = np.atleast_1d(np.asarray(value, dtype=None))": >-
    equivalent: the values are floats or float arrays from the reader; asarray keeps them
  "uvmms_physics/plausibility.py:_angle: -v = np.atleast_1d(np.asarray(value, dtype=float)) => +v = np.atleast_1d(np.asarray(value, ))": >-
    equivalent: the values are floats or float arrays from the reader; asarray keeps them
  "uvmms_physics/plausibility.py:_angle: -if abs(x) <= ANGLE_LIMIT * (1 + 1e-12): => +if abs(x) < ANGLE_LIMIT * (1 + 1e-12):": >-
    equivalent: < and <= differ only at |x| = 2 pi (1 + 1e-12) exactly, which no decimal angle is
  "uvmms_physics/plausibility.py:_length: -v = np.atleast_1d(np.asarray(value, dtype=float)) => +v = np.atleast_1d(np.asarray(value, dtype=None))": >-
    equivalent: the values are floats or float arrays from the reader; asarray keeps them
  "uvmms_physics/plausibility.py:_length: -v = np.atleast_1d(np.asarray(value, dtype=float)) => +v = np.atleast_1d(np.asarray(value, ))": >-
    equivalent: the values are floats or float arrays from the reader; asarray keeps them
  "uvmms_physics/plausibility.py:findings: -if not spec.vehicle.fixed and abs(B - W) > NET_FORCE_WARNING * W and not any(f.error for f in out): => +if not spec.vehicle.fixed and abs(B - W) >= NET_FORCE_WARNING * W and not any(f.error for f in out):": >-
    equivalent: < and <= differ only for |B - W| exactly a quarter of W, sums of decimal masses and volumes that no file hits but by construction; the rule is 'more than 25 %'
  "uvmms_physics/plausibility.py:findings: -tilt = math.acos(min(1.0, BG[2] / np.linalg.norm(BG))) if np.linalg.norm(BG) > 0 else 0.0 => +tilt = math.acos(min(1.0, BG[2] / np.linalg.norm(BG))) if (np.linalg.norm(BG) > 0) or True else 0.0": >-
    equivalent: with |BG| = 0 the ratio is nan, min(1.0, nan) is 1.0 and acos(1) = 0, the same tilt as the guard's 0.0; and |BG[2]| / |BG| never exceeds 1 (a correctly rounded sqrt of a sum of squares is at least each term's root), so min() is a guard only
  "uvmms_physics/plausibility.py:findings: -tilt = math.acos(min(1.0, BG[2] / np.linalg.norm(BG))) if np.linalg.norm(BG) > 0 else 0.0 => +tilt = math.acos(min(2.0, BG[2] / np.linalg.norm(BG))) if np.linalg.norm(BG) > 0 else 0.0": >-
    equivalent: with |BG| = 0 the ratio is nan, min(1.0, nan) is 1.0 and acos(1) = 0, the same tilt as the guard's 0.0; and |BG[2]| / |BG| never exceeds 1 (a correctly rounded sqrt of a sum of squares is at least each term's root), so min() is a guard only
  "uvmms_physics/plausibility.py:findings: -tilt = math.acos(min(1.0, BG[2] / np.linalg.norm(BG))) if np.linalg.norm(BG) > 0 else 0.0 => +tilt = math.acos(min(1.0, BG[2] / np.linalg.norm(BG))) if np.linalg.norm(BG) >= 0 else 0.0": >-
    equivalent: with |BG| = 0 the ratio is nan, min(1.0, nan) is 1.0 and acos(1) = 0, the same tilt as the guard's 0.0; and |BG[2]| / |BG| never exceeds 1 (a correctly rounded sqrt of a sum of squares is at least each term's root), so min() is a guard only
  "uvmms_physics/plausibility.py:findings: -elif tilt > TRIM_WARNING: => +elif tilt >= TRIM_WARNING:": >-
    equivalent: the tilt is an arccosine and the limit radians(15); they are equal only by accident
  "uvmms_physics/system_file.py:FieldReader.__init__: -self.source = source => +self.source = None": >-
    equivalent: a FieldReader's source is never read; the readers raise their errors with their own source argument
  "uvmms_physics/system_file.py:FieldReader.matrix3: -return np.array(default, dtype=float) => +return np.array(default, dtype=None)": >-
    equivalent: every default passed to matrix3 is the float array _ZERO3
  "uvmms_physics/system_file.py:FieldReader.matrix3: -return np.array(default, dtype=float) => +return np.array(default, )": >-
    equivalent: every default passed to matrix3 is the float array _ZERO3
  "uvmms_physics/system_file.py:FieldReader.matrix3: -return np.full((3, 3), np.nan) => +return np.full((3, 3), None)": >-
    equivalent: the placeholder value of a field already reported; parse_system raises SystemFileError before any value of a file with a problem is used
  "uvmms_physics/system_file.py:FieldReader.matrix3: -return np.full((3, 3), np.nan) => +return np.full((4, 3), np.nan)": >-
    equivalent: the placeholder value of a field already reported; parse_system raises SystemFileError before any value of a file with a problem is used
  "uvmms_physics/system_file.py:FieldReader.matrix3: -return np.full((3, 3), np.nan) => +return np.full((3, 4), np.nan)": >-
    equivalent: the placeholder value of a field already reported; parse_system raises SystemFileError before any value of a file with a problem is used
  "uvmms_physics/system_file.py:FieldReader.matrix3: -elif eig[0] + eig[1] < eig[2] * (1 - 1e-9): => +elif eig[0] + eig[1] <= eig[2] * (1 - 1e-9):": >-
    equivalent: the triangle check has a 1e-9 relative margin, so < and <= differ only where the sum of two decimal moments equals the third times (1 - 1e-9), which no file states
  "uvmms_physics/system_file.py:FieldReader.matrix3: -elif eig.min() < -tol: => +elif eig.min() <= -tol:": >-
    equivalent: < and <= differ only for an eigenvalue exactly -1e-12 max(1, max|M|), which eigvalsh of decimal entries does not return but by accident
  "uvmms_physics/system_file.py:FieldReader.vector: -return np.array([self.number(x, f\"{path}[{i}]\", **number_kw) for i, x in enumerate(obj)]) => +return np.array([self.number(x, f\"{path}[{i}]\", ) for i, x in enumerate(obj)])": >-
    killed by test_scenario_file_exact.py::test_each_bad_field_gives_exactly_its_message[negative kp] (outside this group's selection: the system file passes no bounds to vector, the scenario reader does)
  "uvmms_physics/system_file.py:_body: -return _ZERO3 if hydro is not None else rd.matrix3(m.get(key), f\"{path}.{key}\", kind=kind, default=_ZERO3) => +return _ZERO3 if (hydro is not None) and False else rd.matrix3(m.get(key), f\"{path}.{key}\", kind=kind, default=_ZERO3)": >-
    equivalent: on a Fossen body the paper's keys are absent (each one present is reported), so matrix3 returns its default, the same zeros as _ZERO3
  "uvmms_physics/system_file.py:_body: -linear_damping=paper_term(\"linear_damping\", \"damping\"), => +linear_damping=paper_term(\"linear_damping\", None),": >-
    equivalent: matrix3 treats every kind other than 'inertia' and 'psd' as a damping (symmetric part semi-definite), so any other string, or None, reads the same
  "uvmms_physics/system_file.py:_body: -linear_damping=paper_term(\"linear_damping\", \"damping\"), => +linear_damping=paper_term(\"linear_damping\", \"XXdampingXX\"),": >-
    equivalent: matrix3 treats every kind other than 'inertia' and 'psd' as a damping (symmetric part semi-definite), so any other string, or None, reads the same
  "uvmms_physics/system_file.py:_body: -linear_damping=paper_term(\"linear_damping\", \"damping\"), => +linear_damping=paper_term(\"linear_damping\", \"DAMPING\"),": >-
    equivalent: matrix3 treats every kind other than 'inertia' and 'psd' as a damping (symmetric part semi-definite), so any other string, or None, reads the same
  "uvmms_physics/system_file.py:_body: -angular_damping=paper_term(\"angular_damping\", \"damping\"), => +angular_damping=paper_term(\"angular_damping\", None),": >-
    equivalent: matrix3 treats every kind other than 'inertia' and 'psd' as a damping (symmetric part semi-definite), so any other string, or None, reads the same
  "uvmms_physics/system_file.py:_body: -angular_damping=paper_term(\"angular_damping\", \"damping\"), => +angular_damping=paper_term(\"angular_damping\", \"XXdampingXX\"),": >-
    equivalent: matrix3 treats every kind other than 'inertia' and 'psd' as a damping (symmetric part semi-definite), so any other string, or None, reads the same
  "uvmms_physics/system_file.py:_body: -angular_damping=paper_term(\"angular_damping\", \"damping\"), => +angular_damping=paper_term(\"angular_damping\", \"DAMPING\"),": >-
    equivalent: matrix3 treats every kind other than 'inertia' and 'psd' as a damping (symmetric part semi-definite), so any other string, or None, reads the same
  "uvmms_physics/system_file.py:_volume: -if shape is not None and math.isfinite(volume) and abs(volume - shape.volume) > SHAPE_VOLUME_RTOL * shape.volume: => +if shape is not None and math.isfinite(volume) and abs(volume - shape.volume) >= SHAPE_VOLUME_RTOL * shape.volume:": >-
    equivalent: > and >= differ only where the stated volume is exactly 0.1 % from the shape's, a product of pi and decimal sizes that no decimal volume equals
  "uvmms_physics/system_file.py:parse_system: -rd = FieldReader(source) => +rd = FieldReader(None)": >-
    equivalent: a FieldReader's source is never read; parse_system raises SystemFileError with its own source
  "uvmms_physics/system_file.py:parse_system: -vehicle = None => +vehicle = \"\"": >-
    equivalent: the vehicle stays unset only when the vehicle or its body was reported, and then parse_system raises before using it
  "uvmms_physics/system_file.py:parse_system: -fixed = False => +fixed = None": >-
    equivalent: the replacement value of a field already reported; parse_system raises before using it
  "uvmms_physics/system_file.py:parse_system: -fixed = False => +fixed = True": >-
    equivalent: the replacement value of a field already reported; parse_system raises before using it
  "uvmms_physics/system_file.py:parse_system: -tmin, tmax = lim(\"min_force\", -1.0), lim(\"max_force\", 1.0) => +tmin, tmax = lim(\"min_force\", -2.0), lim(\"max_force\", 1.0)": >-
    equivalent: the sign multiplies infinity (no limit given): -2 inf is -inf
  "uvmms_physics/system_file.py:parse_system: -tmin, tmax = lim(\"min_force\", -1.0), lim(\"max_force\", 1.0) => +tmin, tmax = lim(\"min_force\", -1.0), lim(\"max_force\", 2.0)": >-
    equivalent: the sign multiplies infinity (no limit given): 2 inf is inf
  "uvmms_physics/system_file.py:parse_system: -accepted = [] => +accepted = None": >-
    equivalent: the replacement value of a field already reported; parse_system raises before using it
  "uvmms_physics/system_file.py:parse_system: -raise SystemFileError(source, rd.problems or [(\"vehicle\", \"missing\")]) => +raise SystemFileError(source, rd.problems or [(\"XXvehicleXX\", \"missing\")])": >-
    equivalent (never reached): the vehicle is unset only with a problem reported, so rd.problems is never empty here
  "uvmms_physics/system_file.py:parse_system: -raise SystemFileError(source, rd.problems or [(\"vehicle\", \"missing\")]) => +raise SystemFileError(source, rd.problems or [(\"VEHICLE\", \"missing\")])": >-
    equivalent (never reached): the vehicle is unset only with a problem reported, so rd.problems is never empty here
  "uvmms_physics/system_file.py:parse_system: -raise SystemFileError(source, rd.problems or [(\"vehicle\", \"missing\")]) => +raise SystemFileError(source, rd.problems or [(\"vehicle\", \"XXmissingXX\")])": >-
    equivalent (never reached): the vehicle is unset only with a problem reported, so rd.problems is never empty here
  "uvmms_physics/system_file.py:parse_system: -raise SystemFileError(source, rd.problems or [(\"vehicle\", \"missing\")]) => +raise SystemFileError(source, rd.problems or [(\"vehicle\", \"MISSING\")])": >-
    equivalent (never reached): the vehicle is unset only with a problem reported, so rd.problems is never empty here
  "uvmms_physics/yaml_file.py:_expanded_size: -if id(node) in size: => +if id(None) in size:": >-
    equivalent in the result: a node already sized is never pushed again (the extend filter), so the skip is reached only by nodes pushed twice before they were sized, and recounting one gives the same size
  "uvmms_physics/yaml_file.py:_expanded_size: -if not done: => +if done:": >-
    equivalent: the duplicate-key check runs on a mapping's second visit instead of its first; every mapping gets both unless another error ends the walk first, so the same files are refused (one with two faults may name the other first)
  "uvmms_physics/yaml_file.py:_expanded_size: -open_.discard(id(node)) => +open_.discard(None)": >-
    equivalent: a node whose size is known is skipped before the open_ check, so a stale entry in open_ is never consulted
  "uvmms_physics/yaml_file.py:_expanded_size: -open_.discard(id(node)) => +open_.discard(id(None))": >-
    equivalent: a node whose size is known is skipped before the open_ check, so a stale entry in open_ is never consulted
  "uvmms_physics/yaml_file.py:_expanded_size: -stack.extend((c, depth + 1, False) for c in children if id(c) not in size) => +stack.extend((c, depth + 1, False) for c in children if id(None) not in size)": >-
    equivalent in the result: children already sized are pushed again and skipped by the size check at once
  "uvmms_physics/yaml_file.py:read_yaml_file: -if path.exists() and not path.is_file():  # a FIFO or device would block or never end => +if path.exists() and path.is_file():  # a FIFO or device would block or never end": >-
    killed by test_yaml_file.py when its tests run (checked by hand: MUTANT_UNDER_TEST=<this mutant> pytest tests/test_yaml_file.py fails 11 of 12 cases, every file being refused as 'not a regular file'); mutmut's run did not attribute those tests to it
  "uvmms_physics/yaml_file.py:read_yaml_file: -raw = fh.read(MAX_BYTES + 1) => +raw = fh.read(None)": >-
    equivalent in the result (a file over 16 MB is still refused): only the bound on what is read is lost; testing it needs a multi-gigabyte file
  "uvmms_physics/yaml_file.py:read_yaml_file: -raw = fh.read(MAX_BYTES + 1) => +raw = fh.read(MAX_BYTES + 2)": >-
    equivalent: one byte more is read and the decision (more than MAX_BYTES) is the same
  "uvmms_physics/yaml_file.py:read_yaml_file: -text = raw.decode(\"utf-8\") => +text = raw.decode(\"UTF-8\")": >-
    equivalent: the same codec under another spelling
  "uvmms_physics/yaml_file.py:read_yaml_file: -mark = getattr(exc, \"problem_mark\", None) => +mark = getattr(exc, \"problem_mark\", )": >-
    equivalent: every YAMLError PyYAML raises here is a MarkedYAMLError with problem_mark (ReaderError is caught before)
  "uvmms_physics/yaml_file.py:read_yaml_file: -where = f\"line {mark.line + 1}\" if mark is not None else \"\" => +where = f\"line {mark.line + 1}\" if (mark is not None) or True else \"\"": >-
    equivalent: every YAMLError PyYAML raises here carries a problem_mark, so the line is always known
  "uvmms_physics/yaml_file.py:read_yaml_file: -where = f\"line {mark.line + 1}\" if mark is not None else \"\" => +where = f\"line {mark.line + 1}\" if mark is not None else \"XXXX\"": >-
    equivalent: every YAMLError PyYAML raises here carries a problem_mark, so the line is always known
  "uvmms_physics/yaml_file.py:read_yaml_file: -raise error(source, [(where, f\"not valid YAML: {getattr(exc, 'problem', None) or exc}\")]) from None => +raise error(source, [(where, f\"not valid YAML: {getattr(exc, 'problem', ) or exc}\")]) from None": >-
    equivalent: every YAMLError raised here is a MarkedYAMLError, which has a problem attribute
  # --- orchestrator/ and the controllers (mut-core)
  'orchestrator/algorithms.py:register: -ALGORITHM_CLASSES[cls.name] = cls => +ALGORITHM_CLASSES[cls.name] = None': 'killed
    by test_master_contracts.py::test_predictor_corrector_calls_in_order (and every co-simulation test)
    when switched on in a fresh process; in mutmut''s forked workers it cannot take effect: the decorator
    runs when the module is imported, before the mutant is selected'
  'orchestrator/master.py:Execution.__exit__: -return False => +return True': killed by test_master_contracts.py::test_close_frees_every_unit_and_closes_the_observers
    (added after the run) (checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution.__init__: -algorithm: str = "predictor-corrector", corrections:
    int = 1, observers=()): => +algorithm: str = "predictor-corrector", corrections: int = 2, observers=()):'
  : killed by test_master_contracts.py::test_bad_settings_are_refused_with_what_was_expected (added after
    the last batch; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution.__init__: -def __init__(self, system: SystemStructure, *, step_size:
    float, start_time: float = 0.0, => +def __init__(self, system: SystemStructure, *, step_size: float,
    start_time: float = 1.0,'
  : killed by test_master_contracts.py::test_bad_settings_are_refused_with_what_was_expected (added after
    the last batch; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution.__init__: -if algorithm not in ALGORITHMS or algorithm not in ALGORITHM_CLASSES:
    => +if algorithm not in ALGORITHMS and algorithm not in ALGORITHM_CLASSES:'
  : 'equivalent: ALGORITHMS and ALGORITHM_CLASSES hold the same names, so a name missing from one is missing
    from both'
  ? 'orchestrator/master.py:Execution.__init__: -raise ValueError(f"system {system.name!r} is not valid:\n  "
    + "\n  ".join(problems)) => +raise ValueError(f"system {system.name!r} is not valid:\n  " + "XX\n  XX".join(problems))'
  : 'message text: test_master_contracts.py checks that the message names the system and starts the problem
    list; the separator between two problems is not asserted'
  ? 'orchestrator/master.py:Execution.__init__: -self.held: list[str] = []  # units the predictor-corrector
    holds (no FMU state) => +self.held: list[str] = None  # units the predictor-corrector holds (no FMU
    state)'
  : 'equivalent: _plan sets held before anything reads it'
  'orchestrator/master.py:Execution._initialize: -u.setup(self.t0, stop_time) => +u.setup(self.t0, None)': killed
    by test_master_contracts.py::test_initialize_passes_start_values_and_stop_time_and_names_a_failing_unit
    (added during this round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  'orchestrator/master.py:Execution._plan: -best = 0 => +best = 1': killed by test_master_contracts.py::test_an_algebraic_loop_is_reported_by_the_output_where_it_is_cut
    (added during this round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  'orchestrator/master.py:Execution._plan: -best = max(best, lev(src) + 1) => +best = max(best, lev(src) + 2)': killed
    by test_master_contracts.py::test_an_algebraic_loop_is_reported_by_the_output_where_it_is_cut (added
    during this round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution._plan: -deps[(c.name, v.name)] = declared.get(v.name, inputs) =>
    +deps[(c.name, v.name)] = declared.get(v.name, )'
  : killed by test_master_contracts.py::test_an_output_missing_from_model_structure_depends_on_every_input
    (added during this round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution._plan: -deps[(c.name, v.name)] = declared.get(v.name, inputs) =>
    +deps[(c.name, v.name)] = declared.get(v.name, None)'
  : killed by test_master_contracts.py::test_an_output_missing_from_model_structure_depends_on_every_input
    (added during this round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  'orchestrator/master.py:Execution._plan: -for d in deps.get(key, []): => +for d in deps.get(key, ):': 'equivalent:
    lev() is only called with outputs, and every output variable has an entry in deps: the default is
    never used'
  'orchestrator/master.py:Execution._plan: -for d in deps.get(key, []): => +for d in deps.get(key, None):': 'equivalent:
    lev() is only called with outputs, and every output variable has an entry in deps: the default is
    never used'
  'orchestrator/master.py:Execution._plan: -return -1 => +return +1': killed by test_master_contracts.py::test_an_algebraic_loop_is_reported_by_the_output_where_it_is_cut
    (added during this round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  'orchestrator/master.py:Execution._plan: -return -1 => +return -2': 'equivalent: a cut edge counts as
    level -2 instead of -1; -2 + 1 is below best''s floor 0, as -1 + 1 = 0 is: the same levels'
  ? 'orchestrator/master.py:Execution._plan: -self.cs = np.full(len(cons), "", dtype=object)  # String
    connections => +self.cs = None  # String connections'
  : 'killed by test_third_party_fmus.py::test_every_type_connects_records_and_matches_simulate_fmu (outside
    the fast selection: its module fixture compiles and builds FMUs) (added during this round; checked
    with mutmut''s own switch, MUTANT_UNDER_TEST, in the mutants copy)'
  ? 'orchestrator/master.py:Execution._plan: -self.cs = np.full(len(cons), "", dtype=object)  # String
    connections => +self.cs = np.full(len(cons), "", )  # String connections'
  : 'killed by test_third_party_fmus.py::test_every_type_connects_records_and_matches_simulate_fmu (outside
    the fast selection: its module fixture compiles and builds FMUs) (added during this round; checked
    with mutmut''s own switch, MUTANT_UNDER_TEST, in the mutants copy)'
  ? 'orchestrator/master.py:Execution._plan: -self.cs = np.full(len(cons), "", dtype=object)  # String
    connections => +self.cs = np.full(len(cons), "", dtype=None)  # String connections'
  : 'killed by test_third_party_fmus.py::test_every_type_connects_records_and_matches_simulate_fmu (outside
    the fast selection: its module fixture compiles and builds FMUs) (added during this round; checked
    with mutmut''s own switch, MUTANT_UNDER_TEST, in the mutants copy)'
  ? 'orchestrator/master.py:Execution._plan: -self.cs = np.full(len(cons), "", dtype=object)  # String
    connections => +self.cs = np.full(len(cons), "XXXX", dtype=object)  # String connections'
  : 'equivalent: a connection''s get and set are in the same stage (stage[i]), get first, in every sweep:
    its initial value is never passed on'
  ? 'orchestrator/master.py:Execution._plan: -self.cs = np.full(len(cons), "", dtype=object)  # String
    connections => +self.cs = np.full(len(cons), None, dtype=object)  # String connections'
  : 'equivalent: a connection''s get and set are in the same stage (stage[i]), get first, in every sweep:
    its initial value is never passed on (the third-party chain''s String links pass with it)'
  'orchestrator/master.py:Execution._plan: -self.loops.append(f"{key[0]}.{key[1]}") => +self.loops.append(None)': killed
    by test_master_contracts.py::test_an_algebraic_loop_is_reported_by_the_output_where_it_is_cut (added
    during this round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution._plan: -self.loops.append(f"{key[0]}.{key[1]}") => +self.loops.append(f"{key[1]}.{key[1]}")'
  : killed by test_master_contracts.py::test_an_algebraic_loop_is_reported_by_the_output_where_it_is_cut
    (added during this round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution._plan: -src_level = np.array([lev((c.src, c.src_var)) for c in cons],
    dtype=int) => +src_level = np.array([lev((c.src, c.src_var)) for c in cons], )'
  : 'equivalent: the levels are Python ints; np.array makes them int64 either way (and with no connection
    the array is never indexed)'
  ? 'orchestrator/master.py:Execution._plan: -src_level = np.array([lev((c.src, c.src_var)) for c in cons],
    dtype=int) => +src_level = np.array([lev((c.src, c.src_var)) for c in cons], dtype=None)'
  : 'equivalent: the levels are Python ints; np.array makes them int64 either way (and with no connection
    the array is never indexed)'
  'orchestrator/master.py:Execution._plan: -visiting.discard(key) => +visiting.discard(None)': 'equivalent:
    a key is in level once its visit ends, and lev() returns the cached level before it looks at visiting'
  ? 'orchestrator/master.py:Execution._ports: -by_type.setdefault(u.type_of(var_of(i)), []).append(i)
    => +by_type.setdefault(None, []).append(i)'
  : 'killed by test_third_party_fmus.py::test_every_type_connects_records_and_matches_simulate_fmu (outside
    the fast selection: its module fixture compiles and builds FMUs; checked with mutmut''s own switch,
    MUTANT_UNDER_TEST, in the mutants copy): a String link would be moved through the number vector'
  ? 'orchestrator/master.py:Execution._ports: -store = self.cs if vtype == "String" else self.cv => +store
    = self.cs if (vtype == "String") and False else self.cv'
  : 'killed by test_third_party_fmus.py::test_every_type_connects_records_and_matches_simulate_fmu (outside
    the fast selection: its module fixture compiles and builds FMUs; checked with mutmut''s own switch,
    MUTANT_UNDER_TEST, in the mutants copy): a String link would be moved through the number vector'
  ? 'orchestrator/master.py:Execution._ports: -store = self.cs if vtype == "String" else self.cv => +store
    = self.cs if vtype == "STRING" else self.cv'
  : 'killed by test_third_party_fmus.py::test_every_type_connects_records_and_matches_simulate_fmu (outside
    the fast selection: its module fixture compiles and builds FMUs; checked with mutmut''s own switch,
    MUTANT_UNDER_TEST, in the mutants copy): a String link would be moved through the number vector'
  ? 'orchestrator/master.py:Execution._ports: -store = self.cs if vtype == "String" else self.cv => +store
    = self.cs if vtype == "XXStringXX" else self.cv'
  : 'killed by test_third_party_fmus.py::test_every_type_connects_records_and_matches_simulate_fmu (outside
    the fast selection: its module fixture compiles and builds FMUs; checked with mutmut''s own switch,
    MUTANT_UNDER_TEST, in the mutants copy): a String link would be moved through the number vector'
  ? 'orchestrator/master.py:Execution._ports: -store = self.cs if vtype == "String" else self.cv => +store
    = self.cs if vtype == "string" else self.cv'
  : 'killed by test_third_party_fmus.py::test_every_type_connects_records_and_matches_simulate_fmu (outside
    the fast selection: its module fixture compiles and builds FMUs; checked with mutmut''s own switch,
    MUTANT_UNDER_TEST, in the mutants copy): a String link would be moved through the number vector'
  ? 'orchestrator/master.py:Execution._rate_kind: -return "derivative" if u.md.coSimulation.canInterpolateInputs
    else None => +return "DERIVATIVE" if u.md.coSimulation.canInterpolateInputs else None'
  : 'killed by test_third_party_fmus.py::test_a_unit_that_interpolates_its_inputs_gets_input_derivatives
    (outside the fast selection: its module fixture compiles and builds FMUs) (checked with mutmut''s
    own switch, MUTANT_UNDER_TEST, in the mutants copy)'
  ? 'orchestrator/master.py:Execution._rate_kind: -return "derivative" if u.md.coSimulation.canInterpolateInputs
    else None => +return "XXderivativeXX" if u.md.coSimulation.canInterpolateInputs else None'
  : 'killed by test_third_party_fmus.py::test_a_unit_that_interpolates_its_inputs_gets_input_derivatives
    (outside the fast selection: its module fixture compiles and builds FMUs) (checked with mutmut''s
    own switch, MUTANT_UNDER_TEST, in the mutants copy)'
  ? 'orchestrator/master.py:Execution._rate_kind: -return "derivative" if u.md.coSimulation.canInterpolateInputs
    else None => +return "derivative" if (u.md.coSimulation.canInterpolateInputs) and False else None'
  : 'killed by test_third_party_fmus.py::test_a_unit_that_interpolates_its_inputs_gets_input_derivatives
    (outside the fast selection: its module fixture compiles and builds FMUs) (checked with mutmut''s
    own switch, MUTANT_UNDER_TEST, in the mutants copy)'
  ? 'orchestrator/master.py:Execution._step_notes: -"(canGetAndSetFMUstate false): held, i.e. stepped
    once per step with its coupling inputs from " => +"(CANGETANDSETFMUSTATE FALSE): HELD, I.E. STEPPED
    ONCE PER STEP WITH ITS COUPLING INPUTS FROM "'
  : killed by test_master_contracts.py::test_step_notes_say_once_what_the_run_adapted (added during this
    round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution._step_notes: -"(canGetAndSetFMUstate false): held, i.e. stepped
    once per step with its coupling inputs from " => +"(cangetandsetfmustate false): held, i.e. stepped
    once per step with its coupling inputs from "'
  : killed by test_master_contracts.py::test_step_notes_say_once_what_the_run_adapted (added during this
    round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution._step_notes: -"(canGetAndSetFMUstate false): held, i.e. stepped
    once per step with its coupling inputs from " => +"XX(canGetAndSetFMUstate false): held, i.e. stepped
    once per step with its coupling inputs from XX"'
  : killed by test_master_contracts.py::test_step_notes_say_once_what_the_run_adapted (added during this
    round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution._step_notes: -"the start of the step, no state calls (first order
    in that coupling)") => +"THE START OF THE STEP, NO STATE CALLS (FIRST ORDER IN THAT COUPLING)")'
  : killed by test_master_contracts.py::test_step_notes_say_once_what_the_run_adapted (added during this
    round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution._step_notes: -"the start of the step, no state calls (first order
    in that coupling)") => +"XXthe start of the step, no state calls (first order in that coupling)XX")'
  : killed by test_master_contracts.py::test_step_notes_say_once_what_the_run_adapted (added during this
    round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  'orchestrator/master.py:Execution._step_notes: -de = u.md.defaultExperiment => +de = None': killed by
    test_master_contracts.py::test_step_notes_say_once_what_the_run_adapted (added during this round;
    checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution._step_notes: -f"predictor-corrector: {'', ''.join(map(repr, self.held))}
    cannot save and restore its state " / -"(canGetAndSetFMUstate false): held, i.e. stepped once per
    step with its coupling inputs from " / -"the start of the step, no state calls (first order in that
    coupling)") => +None)'
  : killed by test_master_contracts.py::test_step_notes_say_once_what_the_run_adapted (added during this
    round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution._step_notes: -f"predictor-corrector: {'', ''.join(map(repr, self.held))}
    cannot save and restore its state " => +f"predictor-corrector: {'', ''.join(None)} cannot save and
    restore its state "'
  : killed by test_master_contracts.py::test_step_notes_say_once_what_the_run_adapted (added during this
    round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution._step_notes: -f"predictor-corrector: {'', ''.join(map(repr, self.held))}
    cannot save and restore its state " => +f"predictor-corrector: {'', ''.join(map(None, self.held))}
    cannot save and restore its state "'
  : killed by test_master_contracts.py::test_step_notes_say_once_what_the_run_adapted (added during this
    round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution._step_notes: -f"predictor-corrector: {'', ''.join(map(repr, self.held))}
    cannot save and restore its state " => +f"predictor-corrector: {'', ''.join(map(repr, ))} cannot save
    and restore its state "'
  : killed by test_master_contracts.py::test_step_notes_say_once_what_the_run_adapted (added during this
    round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution._step_notes: -f"predictor-corrector: {'', ''.join(map(repr, self.held))}
    cannot save and restore its state " => +f"predictor-corrector: {'', ''.join(map(repr, None))} cannot
    save and restore its state "'
  : killed by test_master_contracts.py::test_step_notes_say_once_what_the_run_adapted (added during this
    round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution._step_notes: -f"predictor-corrector: {'', ''.join(map(repr, self.held))}
    cannot save and restore its state " => +f"predictor-corrector: {'', ''.join(map(self.held))} cannot
    save and restore its state "'
  : killed by test_master_contracts.py::test_step_notes_say_once_what_the_run_adapted (added during this
    round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution._step_notes: -f"predictor-corrector: {'', ''.join(map(repr, self.held))}
    cannot save and restore its state " => +f"predictor-corrector: {''XX, XX''.join(map(repr, self.held))}
    cannot save and restore its state "'
  : killed by test_master_contracts.py::test_step_notes_say_once_what_the_run_adapted (added during this
    round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution._step_notes: -h = float(de.stepSize) if de is not None and de.stepSize
    else None => +h = None'
  : killed by test_master_contracts.py::test_step_notes_say_once_what_the_run_adapted (added during this
    round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution._step_notes: -h = float(de.stepSize) if de is not None and de.stepSize
    else None => +h = float(de.stepSize) if (de is not None and de.stepSize) and False else None'
  : killed by test_master_contracts.py::test_step_notes_say_once_what_the_run_adapted (added during this
    round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution._step_notes: -h = float(de.stepSize) if de is not None and de.stepSize
    else None => +h = float(de.stepSize) if (de is not None and de.stepSize) or True else None'
  : killed by test_master_contracts.py::test_step_notes_say_once_what_the_run_adapted (added during this
    round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution._step_notes: -h = float(de.stepSize) if de is not None and de.stepSize
    else None => +h = float(de.stepSize) if de is None and de.stepSize else None'
  : killed by test_master_contracts.py::test_step_notes_say_once_what_the_run_adapted (added during this
    round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution._step_notes: -h = float(de.stepSize) if de is not None and de.stepSize
    else None => +h = float(de.stepSize) if de is not None or de.stepSize else None'
  : killed by test_master_contracts.py::test_step_notes_say_once_what_the_run_adapted (added during this
    round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution._step_notes: -if h is not None and abs(h - self.H) > 1e-12 * self.H:
    => +if h is None and abs(h - self.H) > 1e-12 * self.H:'
  : killed by test_master_contracts.py::test_step_notes_say_once_what_the_run_adapted (added during this
    round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution._step_notes: -if h is not None and abs(h - self.H) > 1e-12 * self.H:
    => +if h is not None and abs(h + self.H) > 1e-12 * self.H:'
  : killed by test_master_contracts.py::test_step_notes_say_once_what_the_run_adapted (added during this
    round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution._step_notes: -if h is not None and abs(h - self.H) > 1e-12 * self.H:
    => +if h is not None and abs(h - self.H) > 1.000000000001 * self.H:'
  : killed by test_master_contracts.py::test_step_notes_say_once_what_the_run_adapted (added during this
    round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution._step_notes: -if h is not None and abs(h - self.H) > 1e-12 * self.H:
    => +if h is not None and abs(h - self.H) > 1e-12 / self.H:'
  : killed by test_master_contracts.py::test_step_notes_say_once_what_the_run_adapted (added during this
    round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution._step_notes: -if h is not None and abs(h - self.H) > 1e-12 * self.H:
    => +if h is not None and abs(h - self.H) >= 1e-12 * self.H:'
  : 'equivalent: differs only for a step exactly 1e-12 relative off the run''s'
  ? 'orchestrator/master.py:Execution._step_notes: -if h is not None and abs(h - self.H) > 1e-12 * self.H:
    => +if h is not None or abs(h - self.H) > 1e-12 * self.H:'
  : killed by test_master_contracts.py::test_step_notes_say_once_what_the_run_adapted (added during this
    round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution._step_notes: -if self.held and ALGORITHM_CLASSES[self.algorithm].uses_state:
    => +if self.held or ALGORITHM_CLASSES[self.algorithm].uses_state:'
  : killed by test_master_contracts.py::test_step_notes_say_once_what_the_run_adapted (added during this
    round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution.initialize: -raise SimulationError(str(exc), exc.unit, exc.time)
    from None => +raise SimulationError(None, exc.unit, exc.time) from None'
  : killed by test_master_contracts.py::test_initialize_passes_start_values_and_stop_time_and_names_a_failing_unit
    (added during this round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution.initialize: -raise SimulationError(str(exc), exc.unit, exc.time)
    from None => +raise SimulationError(exc.unit, exc.time) from None'
  : killed by test_master_contracts.py::test_initialize_passes_start_values_and_stop_time_and_names_a_failing_unit
    (added during this round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution.initialize: -raise SimulationError(str(exc), exc.unit, exc.time)
    from None => +raise SimulationError(str(None), exc.unit, exc.time) from None'
  : killed by test_master_contracts.py::test_initialize_passes_start_values_and_stop_time_and_names_a_failing_unit
    (added during this round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution.initialize: -raise SimulationError(str(exc), exc.unit, exc.time)
    from None => +raise SimulationError(str(exc), None, exc.time) from None'
  : killed by test_master_contracts.py::test_initialize_passes_start_values_and_stop_time_and_names_a_failing_unit
    (added during this round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution.initialize: -raise SimulationError(str(exc), exc.unit, exc.time)
    from None => +raise SimulationError(str(exc), exc.time) from None'
  : killed by test_master_contracts.py::test_initialize_passes_start_values_and_stop_time_and_names_a_failing_unit
    (added during this round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution.initialize: -raise SimulationError(str(exc), exc.unit, exc.time)
    from None => +raise SimulationError(str(exc), exc.unit, ) from None'
  : killed by test_master_contracts.py::test_initialize_passes_start_values_and_stop_time_and_names_a_failing_unit
    (added during this round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution.initialize: -raise SimulationError(str(exc), exc.unit, exc.time)
    from None => +raise SimulationError(str(exc), exc.unit, None) from None'
  : killed by test_master_contracts.py::test_initialize_passes_start_values_and_stop_time_and_names_a_failing_unit
    (added during this round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  'orchestrator/master.py:Execution.initialize: -self._initialize(stop_time) => +self._initialize(None)': killed
    by test_master_contracts.py::test_initialize_passes_start_values_and_stop_time_and_names_a_failing_unit
    (added during this round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution.run_until: -if abs(self.t0 + n * self.H - stop_time) > 1e-9 * max(1.0,
    abs(stop_time)): => +if abs(self.t0 + n * self.H - stop_time) > 1e-9 * max(2.0, abs(stop_time)):'
  : killed by test_master_contracts.py::test_run_until_steps_on_an_integer_count_and_stops_at_a_signal
    (added during this round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution.run_until: -if abs(self.t0 + n * self.H - stop_time) > 1e-9 * max(1.0,
    abs(stop_time)): => +if abs(self.t0 + n * self.H - stop_time) > 1e-9 / max(1.0, abs(stop_time)):'
  : killed by test_master_contracts.py::test_run_until_steps_on_an_integer_count_and_stops_at_a_signal
    (added during this round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution.run_until: -if abs(self.t0 + n * self.H - stop_time) > 1e-9 * max(1.0,
    abs(stop_time)): => +if abs(self.t0 + n * self.H - stop_time) >= 1e-9 * max(1.0, abs(stop_time)):'
  : 'equivalent: differs only for a stop time exactly 1e-9 relative off a whole number of steps'
  ? 'orchestrator/master.py:Execution.step: -bad = [str(self.system.connections[i]) for i in np.where(~np.isfinite(self.cv))[0][:3]]
    => +bad = [str(self.system.connections[i]) for i in np.where(~np.isfinite(self.cv))[0][:4]]'
  : killed by test_master_contracts.py::test_a_failing_unit_stops_the_step_as_a_simulation_error_and_at_most_three_connections_are_named
    (added during this round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution.step: -bad[0].split(".")[0] if bad else None, self.time) => +bad[0].split(".")[0]
    if (bad) or True else None, self.time)'
  : 'equivalent: the branch runs only when some coupling value is not finite, so bad is never empty'
  ? 'orchestrator/master.py:Execution.step: -raise SimulationError(f"coupling diverged at t = {self.time:.6g}
    s: {'', ''.join(bad)} not finite", => +raise SimulationError(f"coupling diverged at t = {self.time:.6g}
    s: {''XX, XX''.join(bad)} not finite",'
  : killed by test_master_contracts.py::test_a_failing_unit_stops_the_step_as_a_simulation_error_and_at_most_three_connections_are_named
    (added during this round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution.step: -raise SimulationError(str(exc), exc.unit, exc.time) from
    None => +raise SimulationError(None, exc.unit, exc.time) from None'
  : killed by test_master_contracts.py::test_a_failing_unit_stops_the_step_as_a_simulation_error_and_at_most_three_connections_are_named
    (added during this round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution.step: -raise SimulationError(str(exc), exc.unit, exc.time) from
    None => +raise SimulationError(exc.unit, exc.time) from None'
  : killed by test_master_contracts.py::test_a_failing_unit_stops_the_step_as_a_simulation_error_and_at_most_three_connections_are_named
    (added during this round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution.step: -raise SimulationError(str(exc), exc.unit, exc.time) from
    None => +raise SimulationError(str(None), exc.unit, exc.time) from None'
  : killed by test_master_contracts.py::test_a_failing_unit_stops_the_step_as_a_simulation_error_and_at_most_three_connections_are_named
    (added during this round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution.step: -raise SimulationError(str(exc), exc.unit, exc.time) from
    None => +raise SimulationError(str(exc), None, exc.time) from None'
  : killed by test_master_contracts.py::test_a_failing_unit_stops_the_step_as_a_simulation_error_and_at_most_three_connections_are_named
    (added during this round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution.step: -raise SimulationError(str(exc), exc.unit, exc.time) from
    None => +raise SimulationError(str(exc), exc.time) from None'
  : killed by test_master_contracts.py::test_a_failing_unit_stops_the_step_as_a_simulation_error_and_at_most_three_connections_are_named
    (added during this round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution.step: -raise SimulationError(str(exc), exc.unit, exc.time) from
    None => +raise SimulationError(str(exc), exc.unit, ) from None'
  : killed by test_master_contracts.py::test_a_failing_unit_stops_the_step_as_a_simulation_error_and_at_most_three_connections_are_named
    (added during this round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:Execution.step: -raise SimulationError(str(exc), exc.unit, exc.time) from
    None => +raise SimulationError(str(exc), exc.unit, None) from None'
  : killed by test_master_contracts.py::test_a_failing_unit_stops_the_step_as_a_simulation_error_and_at_most_three_connections_are_named
    (added during this round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  'orchestrator/master.py:SignalRecorder.__init__: -self.path = path => +self.path = None': killed by
    test_master_contracts.py::test_signal_recorder_checks_its_signals_and_records_columns_in_signal_order
    (added during this round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  'orchestrator/master.py:SignalRecorder.__init__: -self.recorder = None => +self.recorder = ""': 'equivalent:
    recorder is only tested for truth (close before start); '''' and None are both false'
  ? 'orchestrator/master.py:SignalRecorder.__init__: -self.rename = rename or {}  # signal -> column name
    (default: the signal) => +self.rename = rename and {}  # signal -> column name (default: the signal)'
  : killed by test_master_contracts.py::test_signal_recorder_checks_its_signals_and_records_columns_in_signal_order
    (added during this round; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:SignalRecorder.observe: -vals = np.concatenate([u.get(tr) for u, tr in self.transfers])
    if self.transfers else np.zeros(0) => +vals = np.concatenate([u.get(tr) for u, tr in self.transfers])
    if (self.transfers) or True else np.zeros(0)'
  : killed by test_master_contracts.py::test_signal_recorder_checks_its_signals_and_records_columns_in_signal_order
    (added after the last batch; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:SignalRecorder.observe: -vals = np.concatenate([u.get(tr) for u, tr in self.transfers])
    if self.transfers else np.zeros(0) => +vals = np.concatenate([u.get(tr) for u, tr in self.transfers])
    if self.transfers else np.zeros(1)'
  : killed by test_master_contracts.py::test_signal_recorder_checks_its_signals_and_records_columns_in_signal_order
    (added after the last batch; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:SignalRecorder.observe: -vals = np.concatenate([u.get(tr) for u, tr in self.transfers])
    if self.transfers else np.zeros(0) => +vals = np.concatenate([u.get(tr) for u, tr in self.transfers])
    if self.transfers else np.zeros(None)'
  : killed by test_master_contracts.py::test_signal_recorder_checks_its_signals_and_records_columns_in_signal_order
    (added after the last batch; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  ? 'orchestrator/master.py:SignalRecorder.start: -[v.unit or "" for v in var_of], self.path, types=[v.type
    for v in var_of]) => +[v.unit or "" for v in var_of], self.path, )'
  : 'killed by test_master_contracts.py::test_signal_recorder_interval_edge_dotted_names_and_column_types (added after the run; the mutant put back into the code by hand fails it)'
  ? 'orchestrator/master.py:SignalRecorder.start: -[v.unit or "" for v in var_of], self.path, types=[v.type
    for v in var_of]) => +[v.unit or "" for v in var_of], self.path, types=None)'
  : 'killed by test_master_contracts.py::test_signal_recorder_interval_edge_dotted_names_and_column_types (added after the run; the mutant put back into the code by hand fails it)'
  ? 'orchestrator/master.py:SignalRecorder.start: -[v.unit or "" for v in var_of], self.path, types=[v.type
    for v in var_of]) => +[v.unit or "XXXX" for v in var_of], self.path, types=[v.type for v in var_of])'
  : killed by test_master_contracts.py::test_signal_recorder_checks_its_signals_and_records_columns_in_signal_order
    (added after the last batch; checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy)
  'orchestrator/master.py:SignalRecorder.start: -comp, _, var = s.partition(".") => +comp, _, var = s.rpartition(".")': 'killed by test_master_contracts.py::test_signal_recorder_interval_edge_dotted_names_and_column_types (added after the run; the mutant put back into the code by hand fails it)'
  ? 'orchestrator/master.py:SignalRecorder.start: -if abs(self.every * ex.H - self.interval) > 1e-9 *
    self.interval: => +if abs(self.every * ex.H - self.interval) > 1e-9 / self.interval:'
  : 'killed by test_master_contracts.py::test_signal_recorder_interval_edge_dotted_names_and_column_types (added after the run; the mutant put back into the code by hand fails it)'
  ? 'orchestrator/master.py:SignalRecorder.start: -if abs(self.every * ex.H - self.interval) > 1e-9 *
    self.interval: => +if abs(self.every * ex.H - self.interval) >= 1e-9 * self.interval:'
  : 'equivalent: differs only for an interval exactly 1e-9 relative off a whole number of steps'
  ? 'orchestrator/master.py:SignalRecorder.start: -self.perm = None if perm == list(range(len(order)))
    else np.array(perm, dtype=int) => +self.perm = None if (perm == list(range(len(order)))) and False
    else np.array(perm, dtype=int)'
  : 'equivalent: an identity permutation selects the same values as none'
  ? 'orchestrator/master.py:SignalRecorder.start: -self.perm = None if perm == list(range(len(order)))
    else np.array(perm, dtype=int) => +self.perm = None if perm == list(range(len(order))) else np.array(perm,
    )'
  : 'equivalent: the permutation holds Python ints; np.array makes them int64 either way'
  ? 'orchestrator/master.py:SignalRecorder.start: -self.perm = None if perm == list(range(len(order)))
    else np.array(perm, dtype=int) => +self.perm = None if perm == list(range(len(order))) else np.array(perm,
    dtype=None)'
  : 'equivalent: the permutation holds Python ints; np.array makes them int64 either way'
  ? 'orchestrator/master.py:deferred_signals.__exit__: -signal.signal(sig, handler if handler is not None
    else signal.SIG_DFL) => +signal.signal(sig, handler if (handler is not None) and False else signal.SIG_DFL)'
  : killed by test_master_contracts.py::test_a_signal_inside_the_block_is_noted_and_raised_when_it_ends
    in a plain pytest process (checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy);
    it survives in mutmut's workers, whose SIGINT and SIGTERM handlers are already SIG_DFL
  ? 'orchestrator/master.py:deferred_signals.__exit__: -signal.signal(sig, handler if handler is not None
    else signal.SIG_DFL) => +signal.signal(sig, handler if (handler is not None) or True else signal.SIG_DFL)'
  : 'not tested: differs only when the previous handler was installed outside Python (signal.signal then
    returns None, and restoring None raises TypeError); no test arranges a C-level handler'
  ? 'orchestrator/master.py:deferred_signals.__exit__: -signal.signal(sig, handler if handler is not None
    else signal.SIG_DFL) => +signal.signal(sig, handler if handler is None else signal.SIG_DFL)'
  : killed by test_master_contracts.py::test_a_signal_inside_the_block_is_noted_and_raised_when_it_ends
    in a plain pytest process (checked with mutmut's own switch, MUTANT_UNDER_TEST, in the mutants copy);
    it survives in mutmut's workers, whose SIGINT and SIGTERM handlers are already SIG_DFL
  ? 'uvmms_control/allocation.py:BoundedAllocation.__init__: -self._bits = 1 << np.arange(self.n) => +self._bits
    = 2 << np.arange(self.n)'
  : 'equivalent: the cache key stays a distinct integer for every free set (each bit shifted one place)'
  ? 'uvmms_control/allocation.py:BoundedAllocation.__init__: -self._gtol = 1e-12 * max(1.0, float(np.abs(T).max()))
    => +self._gtol = 1e-12 * max(2.0, float(np.abs(T).max()))'
  : 'equivalent: the KKT release threshold stays at rounding level (1e-12 of max|T| max|w|, moved by a
    factor 2 or max(1, max|T|)^2); the held thrusters'' gradients are either clearly positive or rounding,
    and the results equal scipy''s on 1,500 wrenches (test_allocation.py::test_bounded_equals_lsq_linear)'
  ? 'uvmms_control/allocation.py:BoundedAllocation.__init__: -self._gtol = 1e-12 * max(1.0, float(np.abs(T).max()))
    => +self._gtol = 1e-12 / max(1.0, float(np.abs(T).max()))'
  : 'equivalent: the KKT release threshold stays at rounding level (1e-12 of max|T| max|w|, moved by a
    factor 2 or max(1, max|T|)^2); the held thrusters'' gradients are either clearly positive or rounding,
    and the results equal scipy''s on 1,500 wrenches (test_allocation.py::test_bounded_equals_lsq_linear)'
  ? 'uvmms_control/allocation.py:BoundedAllocation.__init__: -self.iterations = 0  # active-set changes
    of the last solve (diagnostics) => +self.iterations = 1  # active-set changes of the last solve (diagnostics)'
  : killed by test_controller_contracts.py::test_bounded_allocation_counts_its_changes_and_stops_at_max_iter
    (added after round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/allocation.py:BoundedAllocation.__init__: -self.iterations = 0  # active-set changes
    of the last solve (diagnostics) => +self.iterations = None  # active-set changes of the last solve
    (diagnostics)'
  : killed by test_controller_contracts.py::test_bounded_allocation_counts_its_changes_and_stops_at_max_iter
    (added after round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/allocation.py:BoundedAllocation.__init__: -self.max_iter = 10 * self.n + 20 if max_iter
    is None else int(max_iter) => +self.max_iter = 10 * self.n + 20 if (max_iter is None) or True else
    int(max_iter)'
  : killed by test_controller_contracts.py::test_bounded_allocation_counts_its_changes_and_stops_at_max_iter
    (added after round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/allocation.py:BoundedAllocation.__init__: -self.max_iter = 10 * self.n + 20 if max_iter
    is None else int(max_iter) => +self.max_iter = 10 * self.n + 20 if max_iter is None else int(None)'
  : killed by test_controller_contracts.py::test_bounded_allocation_counts_its_changes_and_stops_at_max_iter
    (added after round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/allocation.py:BoundedAllocation.__init__: -self.max_iter = 10 * self.n + 20 if max_iter
    is None else int(max_iter) => +self.max_iter = 10 * self.n + 21 if max_iter is None else int(max_iter)'
  : killed by test_controller_contracts.py::test_bounded_allocation_counts_its_changes_and_stops_at_max_iter
    (added after round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/allocation.py:BoundedAllocation.__init__: -self.max_iter = 10 * self.n + 20 if max_iter
    is None else int(max_iter) => +self.max_iter = 10 * self.n - 20 if max_iter is None else int(max_iter)'
  : killed by test_controller_contracts.py::test_bounded_allocation_counts_its_changes_and_stops_at_max_iter
    (added after round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/allocation.py:BoundedAllocation.__init__: -self.max_iter = 10 * self.n + 20 if max_iter
    is None else int(max_iter) => +self.max_iter = 11 * self.n + 20 if max_iter is None else int(max_iter)'
  : killed by test_controller_contracts.py::test_bounded_allocation_counts_its_changes_and_stops_at_max_iter
    (added after round 1; the mutant put back into the code by hand fails it)
  'uvmms_control/allocation.py:BoundedAllocation._free_pinv: -P = self._pinv_cache.get(key) => +P = None': 'equivalent:
    the cache of free-set pseudo-inverses only saves time; a miss computes the same matrix again (np.linalg.pinv
    of the same columns)'
  ? 'uvmms_control/allocation.py:BoundedAllocation._free_pinv: -P = self._pinv_cache.get(key) => +P =
    self._pinv_cache.get(None)'
  : 'equivalent: the cache of free-set pseudo-inverses only saves time; a miss computes the same matrix
    again (np.linalg.pinv of the same columns)'
  'uvmms_control/allocation.py:BoundedAllocation._free_pinv: -self._pinv_cache[key] = P => +self._pinv_cache[key] = None': 'equivalent:
    the cache of free-set pseudo-inverses only saves time; a miss computes the same matrix again (np.linalg.pinv
    of the same columns)'
  ? 'uvmms_control/allocation.py:BoundedAllocation.allocate: -a = np.where(out, (np.where(zl, lo, hi)
    - u) / d, np.inf) => +a = np.where(out, (np.where(None, lo, hi) - u) / d, np.inf)'
  : 'equivalent in the result: after a step the free thrusters'' values only decide which are held next
    and the step lengths; every iteration solves the free ones afresh and the loop returns only where
    the KKT conditions hold (u in the box, T u the projection of w): results equal scipy''s on 1,500 wrenches
    (test_allocation.py), iteration counts within test_controller_contracts.py::test_bounded_allocation_starts_from_the_clipped_pseudo_inverse''s
    bound'
  ? 'uvmms_control/allocation.py:BoundedAllocation.allocate: -alpha = min(max(float(a[k]), 0.0), 1.0)
    => +alpha = min(max(float(a[k]), 0.0), 2.0)'
  : 'equivalent in the result: after a step the free thrusters'' values only decide which are held next
    and the step lengths; every iteration solves the free ones afresh and the loop returns only where
    the KKT conditions hold (u in the box, T u the projection of w): results equal scipy''s on 1,500 wrenches
    (test_allocation.py), iteration counts within test_controller_contracts.py::test_bounded_allocation_starts_from_the_clipped_pseudo_inverse''s
    bound'
  'uvmms_control/allocation.py:BoundedAllocation.allocate: -at_hi = (z >= hi) & ~at_lo => +at_hi = (z > hi) & ~at_lo': 'equivalent:
    differs only for a value exactly on a limit; that thruster is then held with a step of length 0, the
    same point'
  'uvmms_control/allocation.py:BoundedAllocation.allocate: -at_hi = (z >= hi) & ~at_lo => +at_hi = (z >= hi) & at_lo': killed
    by test_controller_contracts.py::test_bounded_allocation_starts_from_the_clipped_pseudo_inverse (added
    after round 1; the mutant put back into the code by hand fails it)
  'uvmms_control/allocation.py:BoundedAllocation.allocate: -at_lo = (z <= lo) | fixed => +at_lo = (z < lo) | fixed': 'equivalent:
    differs only for a value exactly on a limit; that thruster is then held with a step of length 0, the
    same point'
  'uvmms_control/allocation.py:BoundedAllocation.allocate: -at_lo = (z <= lo) | fixed => +at_lo = (z <= lo) & fixed': killed
    by test_controller_contracts.py::test_bounded_allocation_starts_from_the_clipped_pseudo_inverse (added
    after round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/allocation.py:BoundedAllocation.allocate: -at_lo[j] = at_hi[j] = False  # release j
    => +at_lo[j] = at_hi[j] = None  # release j'
  : 'equivalent: numpy stores None in a bool array as False'
  'uvmms_control/allocation.py:BoundedAllocation.allocate: -d = z - u => +d = z + u': 'equivalent in the
    result: after a step the free thrusters'' values only decide which are held next and the step lengths;
    every iteration solves the free ones afresh and the loop returns only where the KKT conditions hold
    (u in the box, T u the projection of w): results equal scipy''s on 1,500 wrenches (test_allocation.py),
    iteration counts within test_controller_contracts.py::test_bounded_allocation_starts_from_the_clipped_pseudo_inverse''s
    bound'
  ? 'uvmms_control/allocation.py:BoundedAllocation.allocate: -gtol = self._gtol * max(1.0, float(np.abs(w).max()))
    => +gtol = self._gtol * max(2.0, float(np.abs(w).max()))'
  : 'equivalent: the KKT release threshold stays at rounding level (1e-12 of max|T| max|w|, moved by a
    factor 2 or max(1, max|T|)^2); the held thrusters'' gradients are either clearly positive or rounding,
    and the results equal scipy''s on 1,500 wrenches (test_allocation.py::test_bounded_equals_lsq_linear)'
  ? 'uvmms_control/allocation.py:BoundedAllocation.allocate: -if np.all(z >= self.u_min) and np.all(z
    <= self.u_max): => +if np.all(None) and np.all(z <= self.u_max):'
  : 'equivalent: without the fast path the general loop, with no thruster held, computes the same T^+
    w (the pseudo-inverse of all columns times w) and returns it after 0 changes; a z exactly on a limit
    is held there, the same point'
  ? 'uvmms_control/allocation.py:BoundedAllocation.allocate: -if np.all(z >= self.u_min) and np.all(z
    <= self.u_max): => +if np.all(z > self.u_min) and np.all(z <= self.u_max):'
  : 'equivalent: without the fast path the general loop, with no thruster held, computes the same T^+
    w (the pseudo-inverse of all columns times w) and returns it after 0 changes; a z exactly on a limit
    is held there, the same point'
  ? 'uvmms_control/allocation.py:BoundedAllocation.allocate: -if np.all(z >= self.u_min) and np.all(z
    <= self.u_max): => +if np.all(z >= self.u_min) and np.all(None):'
  : 'equivalent: without the fast path the general loop, with no thruster held, computes the same T^+
    w (the pseudo-inverse of all columns times w) and returns it after 0 changes; a z exactly on a limit
    is held there, the same point'
  ? 'uvmms_control/allocation.py:BoundedAllocation.allocate: -if np.all(z >= self.u_min) and np.all(z
    <= self.u_max): => +if np.all(z >= self.u_min) and np.all(z < self.u_max):'
  : 'equivalent: without the fast path the general loop, with no thruster held, computes the same T^+
    w (the pseudo-inverse of all columns times w) and returns it after 0 changes; a z exactly on a limit
    is held there, the same point'
  'uvmms_control/allocation.py:BoundedAllocation.allocate: -if viol[j] <= gtol: => +if viol[j] < gtol:': 'equivalent:
    differs only when the largest KKT violation equals the threshold exactly'
  'uvmms_control/allocation.py:BoundedAllocation.allocate: -k = int(np.argmin(a)) => +k = int(np.argmin(None))': 'equivalent
    in the result: after a step the free thrusters'' values only decide which are held next and the step
    lengths; every iteration solves the free ones afresh and the loop returns only where the KKT conditions
    hold (u in the box, T u the projection of w): results equal scipy''s on 1,500 wrenches (test_allocation.py),
    iteration counts within test_controller_contracts.py::test_bounded_allocation_starts_from_the_clipped_pseudo_inverse''s
    bound'
  'uvmms_control/allocation.py:BoundedAllocation.allocate: -new_hi = zh & (u >= hi) => +new_hi = zh & (u > hi)': 'equivalent:
    differs only for a value exactly on a limit; that thruster is then held with a step of length 0, the
    same point'
  'uvmms_control/allocation.py:BoundedAllocation.allocate: -new_hi[k] |= zh[k] => +new_hi[k] &= zh[k]': 'equivalent
    in the result: after a step the free thrusters'' values only decide which are held next and the step
    lengths; every iteration solves the free ones afresh and the loop returns only where the KKT conditions
    hold (u in the box, T u the projection of w): results equal scipy''s on 1,500 wrenches (test_allocation.py),
    iteration counts within test_controller_contracts.py::test_bounded_allocation_starts_from_the_clipped_pseudo_inverse''s
    bound'
  'uvmms_control/allocation.py:BoundedAllocation.allocate: -new_hi[k] |= zh[k] => +new_hi[k] = zh[k]': 'equivalent
    in the result: after a step the free thrusters'' values only decide which are held next and the step
    lengths; every iteration solves the free ones afresh and the loop returns only where the KKT conditions
    hold (u in the box, T u the projection of w): results equal scipy''s on 1,500 wrenches (test_allocation.py),
    iteration counts within test_controller_contracts.py::test_bounded_allocation_starts_from_the_clipped_pseudo_inverse''s
    bound'
  'uvmms_control/allocation.py:BoundedAllocation.allocate: -new_lo = zl & (u <= lo) => +new_lo = zl & (u < lo)': 'equivalent:
    differs only for a value exactly on a limit; that thruster is then held with a step of length 0, the
    same point'
  'uvmms_control/allocation.py:BoundedAllocation.allocate: -new_lo = zl & (u <= lo) => +new_lo = zl | (u <= lo)': 'equivalent
    in the result: after a step the free thrusters'' values only decide which are held next and the step
    lengths; every iteration solves the free ones afresh and the loop returns only where the KKT conditions
    hold (u in the box, T u the projection of w): results equal scipy''s on 1,500 wrenches (test_allocation.py),
    iteration counts within test_controller_contracts.py::test_bounded_allocation_starts_from_the_clipped_pseudo_inverse''s
    bound'
  ? 'uvmms_control/allocation.py:BoundedAllocation.allocate: -new_lo[k] |= zl[k]  # the argmin variable
    reaches its bound by construction => +new_lo[k] &= zl[k]  # the argmin variable reaches its bound
    by construction'
  : 'equivalent in the result: after a step the free thrusters'' values only decide which are held next
    and the step lengths; every iteration solves the free ones afresh and the loop returns only where
    the KKT conditions hold (u in the box, T u the projection of w): results equal scipy''s on 1,500 wrenches
    (test_allocation.py), iteration counts within test_controller_contracts.py::test_bounded_allocation_starts_from_the_clipped_pseudo_inverse''s
    bound'
  ? 'uvmms_control/allocation.py:BoundedAllocation.allocate: -new_lo[k] |= zl[k]  # the argmin variable
    reaches its bound by construction => +new_lo[k] = zl[k]  # the argmin variable reaches its bound by
    construction'
  : 'equivalent in the result: after a step the free thrusters'' values only decide which are held next
    and the step lengths; every iteration solves the free ones afresh and the loop returns only where
    the KKT conditions hold (u in the box, T u the projection of w): results equal scipy''s on 1,500 wrenches
    (test_allocation.py), iteration counts within test_controller_contracts.py::test_bounded_allocation_starts_from_the_clipped_pseudo_inverse''s
    bound'
  ? 'uvmms_control/allocation.py:BoundedAllocation.allocate: -raise RuntimeError(f"bounded thruster allocation:
    no convergence in {self.max_iter} active-set changes " / -f"(w = {w.tolist()})") => +raise RuntimeError(None)'
  : killed by test_controller_contracts.py::test_bounded_allocation_counts_its_changes_and_stops_at_max_iter
    (added after round 1; the mutant put back into the code by hand fails it)
  'uvmms_control/allocation.py:BoundedAllocation.allocate: -self.iterations = 0 => +self.iterations = 1': killed
    by test_controller_contracts.py::test_bounded_allocation_counts_its_changes_and_stops_at_max_iter
    (added after round 1; the mutant put back into the code by hand fails it)
  'uvmms_control/allocation.py:BoundedAllocation.allocate: -self.iterations = 0 => +self.iterations = None': killed
    by test_controller_contracts.py::test_bounded_allocation_counts_its_changes_and_stops_at_max_iter
    (added after round 1; the mutant put back into the code by hand fails it)
  'uvmms_control/allocation.py:BoundedAllocation.allocate: -self.iterations = it => +self.iterations = None': killed
    by test_controller_contracts.py::test_bounded_allocation_counts_its_changes_and_stops_at_max_iter
    (added after round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/allocation.py:BoundedAllocation.allocate: -u = np.where(free, u + alpha * d, u) =>
    +u = np.where(None, u + alpha * d, u)'
  : 'equivalent in the result: after a step the free thrusters'' values only decide which are held next
    and the step lengths; every iteration solves the free ones afresh and the loop returns only where
    the KKT conditions hold (u in the box, T u the projection of w): results equal scipy''s on 1,500 wrenches
    (test_allocation.py), iteration counts within test_controller_contracts.py::test_bounded_allocation_starts_from_the_clipped_pseudo_inverse''s
    bound'
  ? 'uvmms_control/allocation.py:BoundedAllocation.allocate: -u = np.where(free, u + alpha * d, u) =>
    +u = np.where(free, u + alpha / d, u)'
  : killed by test_controller_contracts.py::test_bounded_allocation_with_a_fixed_and_a_useless_thruster
    (added after round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/allocation.py:BoundedAllocation.allocate: -u = np.where(free, u + alpha * d, u) =>
    +u = np.where(free, u - alpha * d, u)'
  : 'equivalent in the result: after a step the free thrusters'' values only decide which are held next
    and the step lengths; every iteration solves the free ones afresh and the loop returns only where
    the KKT conditions hold (u in the box, T u the projection of w): results equal scipy''s on 1,500 wrenches
    (test_allocation.py), iteration counts within test_controller_contracts.py::test_bounded_allocation_starts_from_the_clipped_pseudo_inverse''s
    bound'
  ? 'uvmms_control/allocation.py:BoundedAllocation.allocate: -u = np.where(new_lo, lo, np.where(new_hi,
    hi, np.minimum(np.maximum(u, lo), hi))) => +u = np.where(None, lo, np.where(new_hi, hi, np.minimum(np.maximum(u,
    lo), hi)))'
  : 'equivalent in the result: after a step the free thrusters'' values only decide which are held next
    and the step lengths; every iteration solves the free ones afresh and the loop returns only where
    the KKT conditions hold (u in the box, T u the projection of w): results equal scipy''s on 1,500 wrenches
    (test_allocation.py), iteration counts within test_controller_contracts.py::test_bounded_allocation_starts_from_the_clipped_pseudo_inverse''s
    bound'
  ? 'uvmms_control/allocation.py:BoundedAllocation.allocate: -u = np.where(new_lo, lo, np.where(new_hi,
    hi, np.minimum(np.maximum(u, lo), hi))) => +u = np.where(new_lo, lo, np.where(None, hi, np.minimum(np.maximum(u,
    lo), hi)))'
  : 'equivalent in the result: after a step the free thrusters'' values only decide which are held next
    and the step lengths; every iteration solves the free ones afresh and the loop returns only where
    the KKT conditions hold (u in the box, T u the projection of w): results equal scipy''s on 1,500 wrenches
    (test_allocation.py), iteration counts within test_controller_contracts.py::test_bounded_allocation_starts_from_the_clipped_pseudo_inverse''s
    bound'
  'uvmms_control/allocation.py:BoundedAllocation.allocate: -viol[fixed] = -np.inf => +viol[fixed] = +np.inf': killed
    by test_controller_contracts.py::test_bounded_allocation_with_a_fixed_and_a_useless_thruster (added
    after round 1; the mutant put back into the code by hand fails it)
  'uvmms_control/allocation.py:BoundedAllocation.allocate: -viol[fixed] = -np.inf => +viol[fixed] = None': killed
    by test_controller_contracts.py::test_bounded_allocation_with_a_fixed_and_a_useless_thruster (added
    after round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/allocation.py:BoundedAllocation.allocate: -with np.errstate(divide="ignore", invalid="ignore"):
    => +with np.errstate(divide="ignore", ):'
  : killed by test_controller_contracts.py::test_bounded_allocation_with_a_fixed_and_a_useless_thruster
    (added after round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/allocation.py:BoundedAllocation.allocate: -with np.errstate(divide="ignore", invalid="ignore"):
    => +with np.errstate(divide="ignore", invalid=None):'
  : killed by test_controller_contracts.py::test_bounded_allocation_with_a_fixed_and_a_useless_thruster
    (added after round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/allocation.py:BoundedAllocation.allocate: -with np.errstate(divide="ignore", invalid="ignore"):
    => +with np.errstate(divide=None, invalid="ignore"):'
  : killed by test_controller_contracts.py::test_bounded_allocation_with_a_fixed_and_a_useless_thruster
    (added after round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/allocation.py:BoundedAllocation.allocate: -with np.errstate(divide="ignore", invalid="ignore"):
    => +with np.errstate(invalid="ignore"):'
  : killed by test_controller_contracts.py::test_bounded_allocation_with_a_fixed_and_a_useless_thruster
    (added after round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/allocation.py:BoundedAllocation.allocate: -zl, zh = free & (z < lo), free & (z > hi)
    => +zl, zh = free & (z < lo), free & (z >= hi)'
  : 'equivalent: differs only for a value exactly on a limit; that thruster is then held with a step of
    length 0, the same point'
  ? 'uvmms_control/allocation.py:BoundedAllocation.allocate: -zl, zh = free & (z < lo), free & (z > hi)
    => +zl, zh = free & (z <= lo), free & (z > hi)'
  : 'equivalent: differs only for a value exactly on a limit; that thruster is then held with a step of
    length 0, the same point'
  ? 'uvmms_control/allocation.py:_Allocation.__init__: -if T.ndim != 2 or T.shape[0] != 6 or T.shape[1]
    < 1: => +if T.ndim != 2 and T.shape[0] != 6 or T.shape[1] < 1:'
  : killed by test_controller_contracts.py::test_allocators_check_the_shape_and_the_limits[BoundedAllocation]
    (added after round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/allocation.py:_Allocation.__init__: -if T.ndim != 2 or T.shape[0] != 6 or T.shape[1]
    < 1: => +if T.ndim != 2 or T.shape[0] != 6 and T.shape[1] < 1:'
  : killed by test_controller_contracts.py::test_allocators_check_the_shape_and_the_limits[BoundedAllocation]
    (added after round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/allocation.py:_Allocation.__init__: -if T.ndim != 2 or T.shape[0] != 6 or T.shape[1]
    < 1: => +if T.ndim != 2 or T.shape[0] != 6 or T.shape[1] < 2:'
  : killed by test_controller_contracts.py::test_allocators_check_the_shape_and_the_limits[BoundedAllocation]
    (added after round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/allocation.py:_Allocation.__init__: -if T.ndim != 2 or T.shape[0] != 6 or T.shape[1]
    < 1: => +if T.ndim != 2 or T.shape[0] != 6 or T.shape[1] <= 1:'
  : killed by test_controller_contracts.py::test_allocators_check_the_shape_and_the_limits[BoundedAllocation]
    (added after round 1; the mutant put back into the code by hand fails it)
  'uvmms_control/allocation.py:_Allocation.__init__: -if np.any(self.u_min > self.u_max): => +if np.any(None):': killed
    by test_controller_contracts.py::test_allocators_check_the_shape_and_the_limits[BoundedAllocation]
    (added after round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/allocation.py:_Allocation.__init__: -if np.any(self.u_min > self.u_max): => +if np.any(self.u_min
    >= self.u_max):'
  : killed by test_controller_contracts.py::test_allocators_check_the_shape_and_the_limits[BoundedAllocation]
    (added after round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/allocation.py:_Allocation.__init__: -raise ValueError("thrust_min must not exceed thrust_max")
    => +raise ValueError("THRUST_MIN MUST NOT EXCEED THRUST_MAX")'
  : killed by test_controller_contracts.py::test_allocators_check_the_shape_and_the_limits[BoundedAllocation]
    (added after round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/allocation.py:_Allocation.__init__: -raise ValueError("thrust_min must not exceed thrust_max")
    => +raise ValueError("XXthrust_min must not exceed thrust_maxXX")'
  : killed by test_controller_contracts.py::test_allocators_check_the_shape_and_the_limits[BoundedAllocation]
    (added after round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/allocation.py:_Allocation.__init__: -raise ValueError("thrust_min must not exceed thrust_max")
    => +raise ValueError(None)'
  : killed by test_controller_contracts.py::test_allocators_check_the_shape_and_the_limits[BoundedAllocation]
    (added after round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/allocation.py:_Allocation.__init__: -raise ValueError(f"thruster_matrix: expected shape
    (6, n), got {T.shape}") => +raise ValueError(None)'
  : killed by test_controller_contracts.py::test_allocators_check_the_shape_and_the_limits[BoundedAllocation]
    (added after round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/allocation.py:_Allocation.saturated: -return (u <= self.u_min) | (u >= self.u_max)
    => +return (u < self.u_min) | (u >= self.u_max)'
  : killed by test_controller_contracts.py::test_bounded_allocation_with_a_fixed_and_a_useless_thruster
    (added after round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/allocation.py:_Allocation.saturated: -return (u <= self.u_min) | (u >= self.u_max)
    => +return (u <= self.u_min) & (u >= self.u_max)'
  : killed by test_controller_contracts.py::test_bounded_allocation_with_a_fixed_and_a_useless_thruster
    (added after round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/allocation.py:_Allocation.saturated: -return (u <= self.u_min) | (u >= self.u_max)
    => +return (u <= self.u_min) | (u > self.u_max)'
  : killed by test_controller_contracts.py::test_bounded_allocation_with_a_fixed_and_a_useless_thruster
    (added after round 1; the mutant put back into the code by hand fails it)
  'uvmms_control/joint_pid.py:JointPID.torque: -tau = tau + tau_ff => +tau = None': killed by test_controller_contracts.py::test_joint_pid_adds_the_feed_forward_before_saturation
    (added after round 1; the mutant put back into the code by hand fails it)
  'uvmms_control/joint_pid.py:JointPID.torque: -tau = tau + tau_ff => +tau = tau - tau_ff': killed by
    test_controller_contracts.py::test_joint_pid_adds_the_feed_forward_before_saturation (added after
    round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/vehicle_pd.py:VehiclePD.__init__: -"[false, false, true, false, false, false]") =>
    +"XX[false, false, true, false, false, false]XX")'
  : killed by test_controller_contracts.py::test_vehicle_pd_refuses_bad_settings_naming_them (added after
    round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/vehicle_pd.py:VehiclePD.__init__: -"[false, false, true, false, false, false]") =>
    +"[FALSE, FALSE, TRUE, FALSE, FALSE, FALSE]")'
  : killed by test_controller_contracts.py::test_vehicle_pd_refuses_bad_settings_naming_them (added after
    round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/vehicle_pd.py:VehiclePD.__init__: -if T.ndim != 2 or T.shape[0] != 6 or T.shape[1]
    < 1: => +if T.ndim != 2 and T.shape[0] != 6 or T.shape[1] < 1:'
  : killed by test_controller_contracts.py::test_vehicle_pd_refuses_bad_settings_naming_them (added after
    round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/vehicle_pd.py:VehiclePD.__init__: -if T.ndim != 2 or T.shape[0] != 6 or T.shape[1]
    < 1: => +if T.ndim != 2 or T.shape[0] != 6 and T.shape[1] < 1:'
  : killed by test_controller_contracts.py::test_vehicle_pd_refuses_bad_settings_naming_them (added after
    round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/vehicle_pd.py:VehiclePD.__init__: -if T.ndim != 2 or T.shape[0] != 6 or T.shape[1]
    < 1: => +if T.ndim != 2 or T.shape[0] != 6 or T.shape[1] < 2:'
  : killed by test_controller_contracts.py::test_vehicle_pd_refuses_bad_settings_naming_them (added after
    round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/vehicle_pd.py:VehiclePD.__init__: -if T.ndim != 2 or T.shape[0] != 6 or T.shape[1]
    < 1: => +if T.ndim != 2 or T.shape[0] != 6 or T.shape[1] <= 1:'
  : killed by test_controller_contracts.py::test_vehicle_pd_refuses_bad_settings_naming_them (added after
    round 1; the mutant put back into the code by hand fails it)
  'uvmms_control/vehicle_pd.py:VehiclePD.__init__: -mask = np.array(dof_mask, dtype=bool) => +mask = np.array(dof_mask, )': killed
    by test_controller_contracts.py::test_vehicle_pd_keeps_its_settings (added after round 1; the mutant
    put back into the code by hand fails it)
  ? 'uvmms_control/vehicle_pd.py:VehiclePD.__init__: -mask = np.array(dof_mask, dtype=bool) => +mask =
    np.array(dof_mask, dtype=None)'
  : killed by test_controller_contracts.py::test_vehicle_pd_keeps_its_settings (added after round 1; the
    mutant put back into the code by hand fails it)
  ? 'uvmms_control/vehicle_pd.py:VehiclePD.__init__: -mask = z_only if mode == "world_depth" else np.ones(6,
    dtype=bool) => +mask = z_only if mode == "world_depth" else np.ones(6, )'
  : killed by test_controller_contracts.py::test_vehicle_pd_keeps_its_settings (added after round 1; the
    mutant put back into the code by hand fails it)
  ? 'uvmms_control/vehicle_pd.py:VehiclePD.__init__: -mask = z_only if mode == "world_depth" else np.ones(6,
    dtype=bool) => +mask = z_only if mode == "world_depth" else np.ones(6, dtype=None)'
  : killed by test_controller_contracts.py::test_vehicle_pd_keeps_its_settings (added after round 1; the
    mutant put back into the code by hand fails it)
  'uvmms_control/vehicle_pd.py:VehiclePD.__init__: -n = T.shape[1] => +n = None': killed by test_controller_contracts.py::test_vehicle_pd_keeps_its_settings
    (added after round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/vehicle_pd.py:VehiclePD.__init__: -raise ValueError("dof_mask: mode ''world_depth''
    controls z only; omit dof_mask or give " => +raise ValueError("XXdof_mask: mode ''world_depth'' controls
    z only; omit dof_mask or give XX"'
  : killed by test_controller_contracts.py::test_vehicle_pd_refuses_bad_settings_naming_them (added after
    round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/vehicle_pd.py:VehiclePD.__init__: -raise ValueError("thruster_matrix: rank < 6, the
    thrusters cannot produce every body wrench") => +raise ValueError("THRUSTER_MATRIX: RANK < 6, THE
    THRUSTERS CANNOT PRODUCE EVERY BODY WRENCH")'
  : killed by test_controller_contracts.py::test_vehicle_pd_refuses_bad_settings_naming_them (added after
    round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/vehicle_pd.py:VehiclePD.__init__: -raise ValueError("thruster_matrix: rank < 6, the
    thrusters cannot produce every body wrench") => +raise ValueError("XXthruster_matrix: rank < 6, the
    thrusters cannot produce every body wrenchXX")'
  : killed by test_controller_contracts.py::test_vehicle_pd_refuses_bad_settings_naming_them (added after
    round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/vehicle_pd.py:VehiclePD.__init__: -raise ValueError("thruster_matrix: rank < 6, the
    thrusters cannot produce every body wrench") => +raise ValueError(None)'
  : killed by test_controller_contracts.py::test_vehicle_pd_refuses_bad_settings_naming_them (added after
    round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/vehicle_pd.py:VehiclePD.__init__: -raise ValueError(f"Unknown mode {mode!r}. Must be
    one of {'', ''.join(repr(m) for m in MODES)}.") => +raise ValueError(None)'
  : killed by test_controller_contracts.py::test_vehicle_pd_refuses_bad_settings_naming_them (added after
    round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/vehicle_pd.py:VehiclePD.__init__: -raise ValueError(f"Unknown mode {mode!r}. Must be
    one of {'', ''.join(repr(m) for m in MODES)}.") => +raise ValueError(f"Unknown mode {mode!r}. Must
    be one of {'', ''.join(None)}.")'
  : killed by test_controller_contracts.py::test_vehicle_pd_refuses_bad_settings_naming_them (added after
    round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/vehicle_pd.py:VehiclePD.__init__: -raise ValueError(f"Unknown mode {mode!r}. Must be
    one of {'', ''.join(repr(m) for m in MODES)}.") => +raise ValueError(f"Unknown mode {mode!r}. Must
    be one of {'', ''.join(repr(None) for m in MODES)}.")'
  : killed by test_controller_contracts.py::test_vehicle_pd_refuses_bad_settings_naming_them (added after
    round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/vehicle_pd.py:VehiclePD.__init__: -raise ValueError(f"Unknown mode {mode!r}. Must be
    one of {'', ''.join(repr(m) for m in MODES)}.") => +raise ValueError(f"Unknown mode {mode!r}. Must
    be one of {''XX, XX''.join(repr(m) for m in MODES)}.")'
  : killed by test_controller_contracts.py::test_vehicle_pd_refuses_bad_settings_naming_them (added after
    round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/vehicle_pd.py:VehiclePD.__init__: -raise ValueError(f"dof_mask: expected 6 booleans,
    got shape {mask.shape}") => +raise ValueError(None)'
  : killed by test_controller_contracts.py::test_vehicle_pd_refuses_bad_settings_naming_them (added after
    round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/vehicle_pd.py:VehiclePD.__init__: -raise ValueError(f"thruster_matrix: expected shape
    (6, n), got {T.shape}") => +raise ValueError(None)'
  : killed by test_controller_contracts.py::test_vehicle_pd_refuses_bad_settings_naming_them (added after
    round 1; the mutant put back into the code by hand fails it)
  'uvmms_control/vehicle_pd.py:VehiclePD.__init__: -self._m = mask.astype(float) => +self._m = mask.astype(None)': 'equivalent:
    astype(None) is astype(float64), the same as astype(float)'
  'uvmms_control/vehicle_pd.py:VehiclePD.__init__: -self.dof_mask = mask => +self.dof_mask = None': killed
    by test_controller_contracts.py::test_vehicle_pd_keeps_its_settings (added after round 1; the mutant
    put back into the code by hand fails it)
  'uvmms_control/vehicle_pd.py:VehiclePD.__init__: -self.kd = self._six(kd, "kd") => +self.kd = self._six(kd, "KD")': killed
    by test_controller_contracts.py::test_vehicle_pd_refuses_bad_settings_naming_them (added after round
    1; the mutant put back into the code by hand fails it)
  'uvmms_control/vehicle_pd.py:VehiclePD.__init__: -self.kd = self._six(kd, "kd") => +self.kd = self._six(kd, "XXkdXX")': killed
    by test_controller_contracts.py::test_vehicle_pd_refuses_bad_settings_naming_them (added after round
    1; the mutant put back into the code by hand fails it)
  'uvmms_control/vehicle_pd.py:VehiclePD.__init__: -self.kd = self._six(kd, "kd") => +self.kd = self._six(kd, None)': killed
    by test_controller_contracts.py::test_vehicle_pd_refuses_bad_settings_naming_them (added after round
    1; the mutant put back into the code by hand fails it)
  'uvmms_control/vehicle_pd.py:VehiclePD.__init__: -self.kp = self._six(kp, "kp") => +self.kp = self._six(kp, "KP")': killed
    by test_controller_contracts.py::test_vehicle_pd_refuses_bad_settings_naming_them (added after round
    1; the mutant put back into the code by hand fails it)
  'uvmms_control/vehicle_pd.py:VehiclePD.__init__: -self.kp = self._six(kp, "kp") => +self.kp = self._six(kp, "XXkpXX")': killed
    by test_controller_contracts.py::test_vehicle_pd_refuses_bad_settings_naming_them (added after round
    1; the mutant put back into the code by hand fails it)
  'uvmms_control/vehicle_pd.py:VehiclePD.__init__: -self.kp = self._six(kp, "kp") => +self.kp = self._six(kp, None)': killed
    by test_controller_contracts.py::test_vehicle_pd_refuses_bad_settings_naming_them (added after round
    1; the mutant put back into the code by hand fails it)
  'uvmms_control/vehicle_pd.py:VehiclePD.__init__: -self.mode = mode => +self.mode = None': killed by
    test_controller_contracts.py::test_vehicle_pd_keeps_its_settings (added after round 1; the mutant
    put back into the code by hand fails it)
  'uvmms_control/vehicle_pd.py:VehiclePD.__init__: -self.n_thrusters = n => +self.n_thrusters = None': killed
    by test_controller_contracts.py::test_vehicle_pd_keeps_its_settings (added after round 1; the mutant
    put back into the code by hand fails it)
  'uvmms_control/vehicle_pd.py:VehiclePD.__init__: -self.thrust_max = self.allocator.u_max => +self.thrust_max = None': killed
    by test_controller_contracts.py::test_vehicle_pd_keeps_its_settings (added after round 1; the mutant
    put back into the code by hand fails it)
  'uvmms_control/vehicle_pd.py:VehiclePD.__init__: -self.thrust_min = self.allocator.u_min => +self.thrust_min = None': killed
    by test_controller_contracts.py::test_vehicle_pd_keeps_its_settings (added after round 1; the mutant
    put back into the code by hand fails it)
  ? 'uvmms_control/vehicle_pd.py:VehiclePD._six: -raise ValueError(f"{name}: expected 6 finite gains,
    got {a}") => +raise ValueError(None)'
  : killed by test_controller_contracts.py::test_vehicle_pd_refuses_bad_settings_naming_them (added after
    round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/vehicle_pd.py:VehiclePD.evaluate: -rpy = np.array([math.atan2(R[2, 1], R[2, 2]), -math.asin(min(1.0,
    max(-1.0, R[2, 0]))), => +rpy = np.array([math.atan2(R[2, 1], R[2, 2]), -math.asin(min(1.0, max(-2.0,
    R[2, 0]))),'
  : killed by test_controller_contracts.py::test_vehicle_pd_outputs_are_what_they_say (added after round
    1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/vehicle_pd.py:VehiclePD.evaluate: -rpy = np.array([math.atan2(R[2, 1], R[2, 2]), -math.asin(min(1.0,
    max(-1.0, R[2, 0]))), => +rpy = np.array([math.atan2(R[2, 1], R[2, 2]), -math.asin(min(2.0, max(-1.0,
    R[2, 0]))),'
  : killed by test_controller_contracts.py::test_vehicle_pd_outputs_are_what_they_say (added after round
    1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/vehicle_pd.py:VehiclePD.evaluate: -saturated=saturated, alloc_residual=tw - w_b) =>
    +saturated=saturated, alloc_residual=tw + w_b)'
  : killed by test_controller_contracts.py::test_vehicle_pd_outputs_are_what_they_say (added after round
    1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/vehicle_pd.py:VehiclePD.evaluate: -wrench_body=np.concatenate([tw[3:], tw[:3]]), error=e,
    error_rate=ed, => +wrench_body=np.concatenate([tw[3:], tw[:3]]), error=e, error_rate=None,'
  : killed by test_controller_contracts.py::test_vehicle_pd_outputs_are_what_they_say (added after round
    1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/vehicle_pd.py:rot_from_quat: -[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x
    * z + w * y)], => +[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z - w * y)],'
  : killed by test_controller_contracts.py::test_rot_from_quat_is_the_rotation_of_the_quaternion (added
    after round 1; the mutant put back into the code by hand fails it)
  ? 'uvmms_control/vehicle_pd.py:rot_from_quat: -[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x
    * z + w * y)], => +[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 3 * (x * z + w * y)],'
  : killed by test_controller_contracts.py::test_rot_from_quat_is_the_rotation_of_the_quaternion (added
    after round 1; the mutant put back into the code by hand fails it)

  # --- uvmms_control: scenario_spec, scenario_reader (mut-files)
  "uvmms_control/scenario_spec.py:_is_multiple: -return abs(x - n * h) <= _GRID_TOL * max(abs(x), h) => +return abs(x - n * h) < _GRID_TOL * max(abs(x), h)": >-
    equivalent: < and <= differ only where the remainder equals 1e-9 max(|x|, h) to the last bit, a tolerance edge no step size or window edge in a file lands on (test_grid_rules checks 5e-10 inside and 2e-9 outside)
  "uvmms_control/scenario_spec.py:_grid_problems: -if not _is_multiple(h, dt) or dt > h * (1 + _GRID_TOL): => +if not _is_multiple(h, dt) or dt > h * (2 + _GRID_TOL):": >-
    equivalent: for h < dt < 2 h, _is_multiple(h, dt) already fails (round(h/dt) = 1 leaves dt - h > 1e-9 dt outside a sliver of width 1e-18 h below float resolution); the second clause matters only for dt >= h / 1e-9, where both bounds hold
  "uvmms_control/scenario_spec.py:_grid_problems: -if t0 < b < t1 and not _is_multiple(b - t0, h): => +if t0 <= b < t1 and not _is_multiple(b - t0, h):": >-
    equivalent: an edge at b = start_time gives b - t0 = 0, a multiple of every step size, so it is never reported either way
  "uvmms_control/scenario_reader.py:_Reader.reference: -return Constant(0.0) => +return Constant(1.0)": >-
    equivalent: the placeholder is returned only after the reference's problems are recorded, and parse_scenario raises on any problem before a Scenario holding it is built
  "uvmms_control/scenario_reader.py:_Reader.reference: -return Constant(0.0) => +return Constant(None)": >-
    equivalent: the placeholder is returned only after the reference's problems are recorded, and parse_scenario raises on any problem before a Scenario holding it is built
  "uvmms_control/scenario_reader.py:_check_equilibrium_starts: -_, bad = equilibrium_integral(a.ki, tau, False) => +_, bad = equilibrium_integral(a.ki, tau, None)": >-
    equivalent: the third argument (feed-forward on) is only tested for truth; None and False are both false
  "uvmms_control/scenario_reader.py:_gains_arm: -m = rd.mapping(obj, path, (\"kp\", \"ki\", \"kd\"), ()) => +m = rd.mapping(obj, path, (\"kp\", \"ki\", \"kd\"), )": >-
    equivalent: () is FieldReader.mapping's default for the optional keys
  "uvmms_control/scenario_reader.py:_vehicle_controller: -mask = np.array(dm, dtype=bool) => +mask = np.array(dm, dtype=None)": >-
    equivalent: dm has been checked to be a list of six Python bools, from which numpy infers dtype bool
  "uvmms_control/scenario_reader.py:_vehicle_controller: -mask = np.array(dm, dtype=bool) => +mask = np.array(dm, )": >-
    equivalent: dm has been checked to be a list of six Python bools, from which numpy infers dtype bool
  "uvmms_control/scenario_reader.py:_check_equilibrium_starts: -x0 = coarse.initial_state(model, p=init.position, rpy=init.rpy, nu=init.twist, q=init.q, qd=init.qd) => +x0 = coarse.initial_state(model, p=None, rpy=init.rpy, nu=init.twist, q=init.q, qd=init.qd)": >-
    equivalent: the static torques depend on the attitude and the joint angles only (GravityFeedforward.torque takes Q and q); the position, twist and joint rates of x0 do not enter
  "uvmms_control/scenario_reader.py:_check_equilibrium_starts: -x0 = coarse.initial_state(model, p=init.position, rpy=init.rpy, nu=init.twist, q=init.q, qd=init.qd) => +x0 = coarse.initial_state(model, p=init.position, rpy=init.rpy, nu=None, q=init.q, qd=init.qd)": >-
    equivalent: the static torques depend on the attitude and the joint angles only (GravityFeedforward.torque takes Q and q); the position, twist and joint rates of x0 do not enter
  "uvmms_control/scenario_reader.py:_check_equilibrium_starts: -x0 = coarse.initial_state(model, p=init.position, rpy=init.rpy, nu=init.twist, q=init.q, qd=init.qd) => +x0 = coarse.initial_state(model, p=init.position, rpy=init.rpy, nu=init.twist, q=init.q, qd=None)": >-
    equivalent: the static torques depend on the attitude and the joint angles only (GravityFeedforward.torque takes Q and q); the position, twist and joint rates of x0 do not enter
  "uvmms_control/scenario_reader.py:_check_equilibrium_starts: -x0 = coarse.initial_state(model, p=init.position, rpy=init.rpy, nu=init.twist, q=init.q, qd=init.qd) => +x0 = coarse.initial_state(model, rpy=init.rpy, nu=init.twist, q=init.q, qd=init.qd)": >-
    equivalent: the static torques depend on the attitude and the joint angles only (GravityFeedforward.torque takes Q and q); the position, twist and joint rates of x0 do not enter
  "uvmms_control/scenario_reader.py:_check_equilibrium_starts: -x0 = coarse.initial_state(model, p=init.position, rpy=init.rpy, nu=init.twist, q=init.q, qd=init.qd) => +x0 = coarse.initial_state(model, p=init.position, rpy=init.rpy, q=init.q, qd=init.qd)": >-
    equivalent: the static torques depend on the attitude and the joint angles only (GravityFeedforward.torque takes Q and q); the position, twist and joint rates of x0 do not enter
  "uvmms_control/scenario_reader.py:_check_equilibrium_starts: -x0 = coarse.initial_state(model, p=init.position, rpy=init.rpy, nu=init.twist, q=init.q, qd=init.qd) => +x0 = coarse.initial_state(model, p=init.position, rpy=init.rpy, nu=init.twist, q=init.q, )": >-
    equivalent: the static torques depend on the attitude and the joint angles only (GravityFeedforward.torque takes Q and q); the position, twist and joint rates of x0 do not enter
  "uvmms_control/scenario_reader.py:_vehicle_controller: -allocation = \"pseudo-inverse\" => +allocation = None": >-
    equivalent: the fallback follows a reported bad allocation, and parse_scenario raises before the controller is built; no check or message reads the allocation
  "uvmms_control/scenario_reader.py:_vehicle_controller: -allocation = \"pseudo-inverse\" => +allocation = \"XXpseudo-inverseXX\"": >-
    equivalent: the fallback follows a reported bad allocation, and parse_scenario raises before the controller is built; no check or message reads the allocation
  "uvmms_control/scenario_reader.py:_vehicle_controller: -allocation = \"pseudo-inverse\" => +allocation = \"PSEUDO-INVERSE\"": >-
    equivalent: the fallback follows a reported bad allocation, and parse_scenario raises before the controller is built; no check or message reads the allocation
  "uvmms_control/scenario_reader.py:_vehicle_controller: -mask = np.ones(6, bool) => +mask = np.ones(6, None)": >-
    equivalent in the result: the fallback follows a reported bad dof_mask (the reader raises), and until then it is only indexed 0-5 for truth (missing references), where float ones and a seventh entry change nothing
  "uvmms_control/scenario_reader.py:_vehicle_controller: -mask = np.ones(6, bool) => +mask = np.ones(6, )": >-
    equivalent in the result: the fallback follows a reported bad dof_mask (the reader raises), and until then it is only indexed 0-5 for truth (missing references), where float ones and a seventh entry change nothing
  "uvmms_control/scenario_reader.py:_vehicle_controller: -mask = np.ones(6, bool) => +mask = np.ones(7, bool)": >-
    equivalent in the result: the fallback follows a reported bad dof_mask (the reader raises), and until then it is only indexed 0-5 for truth (missing references), where float ones and a seventh entry change nothing
  "uvmms_control/scenario_reader.py:_arms: -specs[k] = ArmControlSpec(name=name, index=k, mode=mode.name) => +specs[k] = None": >-
    equivalent: an arm left None is filled in after the loop with the same passive ArmControlSpec (name, index, mode 'passive')
  "uvmms_control/scenario_reader.py:_arms: -v = default => +v = None": >-
    equivalent: the fallback follows a reported bad feedforward or start, and parse_scenario raises before the arm is used
  "uvmms_control/scenario_reader.py:parse_scenario: -rd = _Reader(source) => +rd = _Reader(None)": >-
    equivalent: the reader stores its source but builds no message from it; parse_scenario gives the source to ScenarioFileError itself
  "uvmms_control/scenario_reader.py:_vehicle_controller: -lm = rd.mapping(lim, \"vehicle_controller.thrust_limits\", (\"min\", \"max\"), ()) or {} => +lm = rd.mapping(lim, \"vehicle_controller.thrust_limits\", (\"min\", \"max\"), ) or {}": >-
    equivalent: () is FieldReader.mapping's default for the optional keys
  "uvmms_control/scenario_reader.py:_vehicle_controller: -return np.full(n, rd.number(v, p)) if v is not None else np.full(n, np.nan) => +return np.full(n, rd.number(v, p)) if (v is not None) or True else np.full(n, np.nan)": >-
    equivalent: v is None only when the mapping has already reported that key as missing, and FieldReader.bad keeps one problem per field, so the second report is dropped; the reader raises either way
  # --- uvmms_control/scenario_reader.py (mut-scen: the reader's second run)
  "uvmms_control/scenario_reader.py:load_scenario: -return parse_scenario(data, str(path), base_dir=path.resolve().parent) => +return parse_scenario(data, str(path), base_dir=None)": >-
    equivalent: without base_dir parse_scenario takes Path(source).resolve().parent, and the source it is given is str(path), so the folder is path.resolve().parent either way
  "uvmms_control/scenario_reader.py:load_scenario: -return parse_scenario(data, str(path), base_dir=path.resolve().parent) => +return parse_scenario(data, str(path), )": >-
    equivalent: without base_dir parse_scenario takes Path(source).resolve().parent, and the source it is given is str(path), so the folder is path.resolve().parent either way
  "uvmms_control/scenario_reader.py:parse_scenario: -sys_path = Path() => +sys_path = None": >-
    equivalent: the placeholder is kept only when no system was loaded, and then parse_scenario raises before anything reads sys_path; a loaded system always sets it
  "uvmms_control/scenario_reader.py:parse_scenario: -+ (first[0] if first else \"\")) => ++ (first[0] if (first) or True else \"\"))": >-
    equivalent: every SystemFileError the system reader raises lists at least one problem (each raise is guarded by a non-empty problem list), so its text has a first line and the else branch is never taken
  "uvmms_control/scenario_reader.py:parse_scenario: -+ (first[0] if first else \"\")) => ++ (first[0] if first else \"XXXX\"))": >-
    equivalent: every SystemFileError the system reader raises lists at least one problem (each raise is guarded by a non-empty problem list), so its text has a first line and the else branch is never taken
  "uvmms_control/scenario_reader.py:parse_scenario: -h_ok = math.isfinite(h) and h > 0 => +h_ok = math.isfinite(h) or h > 0": >-
    equivalent: h_ok is false only for a step_size the reader has refused (not finite, or not positive); it only picks the defaults of integration_step and record.interval, which are not validated and are never used, because parse_scenario raises on the step_size problem before the grid is checked or a Scenario built
  "uvmms_control/scenario_reader.py:parse_scenario: -h_ok = math.isfinite(h) and h > 0 => +h_ok = math.isfinite(h) and h >= 0": >-
    equivalent: h_ok is false only for a step_size the reader has refused (not finite, or not positive); it only picks the defaults of integration_step and record.interval, which are not validated and are never used, because parse_scenario raises on the step_size problem before the grid is checked or a Scenario built
  "uvmms_control/scenario_reader.py:parse_scenario: -dt_default = min(DEFAULT_INTEGRATION_STEP, h) if h_ok else DEFAULT_INTEGRATION_STEP => +dt_default = min(DEFAULT_INTEGRATION_STEP, h) if (h_ok) or True else DEFAULT_INTEGRATION_STEP": >-
    equivalent: the else branch is taken only for a step_size the reader has refused, and then parse_scenario raises on that problem before the default integration step is checked or used
  "uvmms_control/scenario_reader.py:parse_scenario: -default=h if h_ok else DEFAULT_STEP_SIZE) => +default=h if (h_ok) or True else DEFAULT_STEP_SIZE)": >-
    equivalent: the else branch is taken only for a step_size the reader has refused, and then parse_scenario raises on that problem before the default record interval is checked or used
  "uvmms_control/scenario_reader.py:parse_scenario: -signals = SIGNALS => +signals = None": >-
    equivalent: this survivor is the fallback after a reported bad record.signals (parse_scenario raises before a RecordSpec is built); the same change of the default for an absent list is killed by test_defaults_and_derived_values (record.signals == SIGNALS)
  "uvmms_control/scenario_reader.py:parse_scenario: -current = make_current(top[\"current\"], \"current\") => +current = make_current(top[\"current\"], )": >-
    equivalent: "current" is make_current's default for the field path (the bad-current cases of test_scenario_file_exact.py check the path current.*)
  "uvmms_control/scenario_reader.py:parse_scenario: -payload = parse_payload(top[\"payload\"], model, \"payload\") => +payload = parse_payload(top[\"payload\"], model, )": >-
    equivalent: "payload" is parse_payload's default for the field path (the bad-payload case of test_scenario_file_exact.py checks the path payload.*)
  # --- orchestrator/master.py (mut-scen: the master's third run, after the speed changes)
  "orchestrator/master.py:Execution._plan: -stage = np.array([max(src_level[i], need[(c.src, c.src_var)] - 1) for i, c in enumerate(cons)], dtype=int) => +stage = np.array([max(src_level[i], need[(c.src, c.src_var)] - 1) for i, c in enumerate(cons)], dtype=None)": >-
    equivalent: every element is a Python int (max of ints), from which numpy infers an integer array; the stages are only compared with ints
  "orchestrator/master.py:Execution._plan: -stage = np.array([max(src_level[i], need[(c.src, c.src_var)] - 1) for i, c in enumerate(cons)], dtype=int) => +stage = np.array([max(src_level[i], need[(c.src, c.src_var)] - 1) for i, c in enumerate(cons)], )": >-
    equivalent: every element is a Python int (max of ints), from which numpy infers an integer array; the stages are only compared with ints
  "orchestrator/master.py:Execution._step_notes: -whole = abs(self.H / h - round(self.H / h)) < 1e-9 and round(self.H / h) >= 1 => +whole = abs(self.H / h - round(self.H / h)) <= 1e-9 and round(self.H / h) >= 1": >-
    equivalent: < and <= differ only for a ratio H/h exactly 1e-9 from an integer to the last bit, which no pair of step sizes a unit declares and a run uses lands on (test_step_notes_say_once_what_the_run_adapted checks whole and not-whole ratios)
  "orchestrator/master.py:Execution._plan: -sets += self._ports(ci_comp, [i for i, c in enumerate(cons) if c.dst == name and stage[i] == L], \"set\") => +sets += self._ports(ci_comp, [i for i, c in enumerate(cons) if c.dst == name and stage[i] == L], None)": >-
    equivalent: _ports tests only side == "get"; every other value builds the set transfers
  "orchestrator/master.py:Execution._plan: -for q in self._ports(p.comp, [int(c) for c in p.conns if int(c) in coupled_conns], \"set\")] => +for q in self._ports(p.comp, [int(c) for c in p.conns if int(c) in coupled_conns], None)]": >-
    equivalent: _ports tests only side == "get"; every other value builds the set transfers
  "orchestrator/master.py:Execution._plan: -sets += self._ports(ci_comp, [i for i, c in enumerate(cons) if c.dst == name and stage[i] == L], \"set\") => +sets += self._ports(ci_comp, [i for i, c in enumerate(cons) if c.dst == name and stage[i] == L], \"XXsetXX\")": >-
    equivalent: _ports tests only side == "get"; every other value builds the set transfers
  "orchestrator/master.py:Execution._plan: -for q in self._ports(p.comp, [int(c) for c in p.conns if int(c) in coupled_conns], \"set\")] => +for q in self._ports(p.comp, [int(c) for c in p.conns if int(c) in coupled_conns], \"XXsetXX\")]": >-
    equivalent: _ports tests only side == "get"; every other value builds the set transfers
  "orchestrator/master.py:Execution._plan: -sets += self._ports(ci_comp, [i for i, c in enumerate(cons) if c.dst == name and stage[i] == L], \"set\") => +sets += self._ports(ci_comp, [i for i, c in enumerate(cons) if c.dst == name and stage[i] == L], \"SET\")": >-
    equivalent: _ports tests only side == "get"; every other value builds the set transfers
  "orchestrator/master.py:Execution._plan: -for q in self._ports(p.comp, [int(c) for c in p.conns if int(c) in coupled_conns], \"set\")] => +for q in self._ports(p.comp, [int(c) for c in p.conns if int(c) in coupled_conns], \"SET\")]": >-
    equivalent: _ports tests only side == "get"; every other value builds the set transfers
  # --- issue 31 (the current and the thruster model): single mutants
  "uvmms_physics/current.py:CurrentSampler.__init__: -self._w, self._w0 = np.zeros((0, 3)), 0  # the current block of noise samples, from w_{_w0} => +self._w, self._w0 = np.zeros((0, 4)), 0  # the current block of noise samples, from w_{_w0}": >-
    equivalent: the empty block is replaced at the first draw; its shape[0] is 0 either way
  "uvmms_physics/current.py:CurrentSampler.index: -if abs(t - (self.t0 + k * self.h)) > 1e-9 * max(1.0, abs(t)): => +if abs(t - (self.t0 + k * self.h)) >= 1e-9 * max(1.0, abs(t)):": >-
    equivalent: an exact-boundary comparison on a 1e-9 relative slack; no grid time lies on it
  "uvmms_physics/current.py:GaussMarkovCurrent.to_dict: -\"initial\": self.initial if isinstance(self.initial, str) else np.asarray(self.initial).tolist()} => +\"initial\": self.initial if (isinstance(self.initial, str)) and False else np.asarray(self.initial).tolist()}": >-
    equivalent: np.asarray('mean').tolist() is the string 'mean' again
  "uvmms_physics/current.py:make_current: -rd = FieldReader(\"<current>\") => +rd = FieldReader(None)": >-
    equivalent: the FieldReader's file name appears only in the SystemFileError it would raise; make_current raises its own CurrentSpecError from rd.problems (field, message)
  "uvmms_physics/current.py:make_current: -rd = FieldReader(\"<current>\") => +rd = FieldReader(\"XX<current>XX\")": >-
    equivalent: the FieldReader's file name appears only in the SystemFileError it would raise; make_current raises its own CurrentSpecError from rd.problems (field, message)
  "uvmms_physics/current.py:make_current: -rd = FieldReader(\"<current>\") => +rd = FieldReader(\"<CURRENT>\")": >-
    equivalent: the FieldReader's file name appears only in the SystemFileError it would raise; make_current raises its own CurrentSpecError from rd.problems (field, message)
  "uvmms_physics/current.py:make_current: -model = None => +model = \"\"": >-
    equivalent: every branch assigns model before it is returned, or a problem raises first
  "uvmms_physics/current.py:make_current: -model = TableCurrent(t, v.reshape(-1, 3)) => +model = TableCurrent(t, v.reshape(-2, 3))": >-
    equivalent: numpy takes any negative size as the unknown dimension
  "uvmms_physics/current.py:make_current: -seed = 0 => +seed = 1": >-
    equivalent: the placeholder after a reported bad seed; the reader raises before a model holds it
  "uvmms_physics/thrusters.py:ThrusterModel.__post_init__: -v = np.array(getattr(self, key), dtype=float).reshape(-1) => +v = np.array(getattr(self, key), dtype=float).reshape(-2)": >-
    equivalent: numpy takes any negative size as the unknown dimension
  "uvmms_physics/thrusters.py:ThrusterModel.command: -return np.clip(np.where(u >= 0, u / self.curve.f_max, u / -self.curve.f_min), -1.0, 1.0) => +return np.clip(np.where(u > 0, u / self.curve.f_max, u / -self.curve.f_min), -1.0, 1.0)": >-
    equivalent: at u = 0 both branches give a zero command (0 / F(1) = 0 / |F(-1)| = 0)
  "uvmms_physics/thrusters.py:curve_problems: -elif np.any(np.diff(f)[(f[:-1] != 0) & (f[1:] != 0)] <= 0): => +elif np.any(np.diff(f)[(f[:-1] != 0) | (f[1:] != 0)] <= 0):": >-
    equivalent: the extra segments have one end at 0 and the other not; the table is non-decreasing here (checked just before), so their difference is positive and they never fail the test
  "uvmms_physics/thrusters.py:curve_problems: -elif np.any(np.diff(f)[(f[:-1] != 0) & (f[1:] != 0)] <= 0): => +elif np.any(np.diff(f)[(f[:+1] != 0) & (f[1:] != 0)] <= 0):": >-
    equivalent: f[:1] broadcasts f[0], which is negative here (checked just before), so the mask is f[1:] != 0: the extra segments start at 0 and end above it (positive differences)
  # --- issue 31 (the study package): single mutants
  "uvmms/study/samplers.py:factorial: -return list(itertools.product(*axes)) if axes else [()] => +return list(itertools.product(*axes)) if (axes) or True else [()]": >-
    equivalent: itertools.product() of no axes is [()], the one empty combination
  "uvmms/study/samplers.py:unit_samples: -warnings.simplefilter(\"ignore\", UserWarning) => +warnings.simplefilter(\"ignore\", )": >-
    equivalent: inside the block only scipy's Sobol draw runs; ignoring every warning there instead of its UserWarning (the power-of-two note) hides nothing else
  "uvmms/study/spec.py:_runs: -v = float(rd.number(paths.get(docs[root], keys, ps), ps)) * float(v) => +v = float(rd.number(paths.get(docs[root], keys, ps), None)) * float(v)": >-
    equivalent: read_study checks first that every scaled path holds a number in the base file, so this path name never reaches a message
  "uvmms/study/spec.py:_runs: -v = float(rd.number(paths.get(docs[root], keys, ps), ps)) * float(v) => +v = float(rd.number(paths.get(docs[root], keys, None), ps)) * float(v)": >-
    equivalent: read_study checks first that every scaled path exists and holds a number, so the lookup never fails and its path name never reaches a message
  "uvmms/study/paths.py:_step: -raise PathError(f\"{path!r}: {shown or 'the file'} is not a mapping, so it has no key {key!r}\") => +raise PathError(f\"{path!r}: {shown or 'XXthe fileXX'} is not a mapping, so it has no key {key!r}\")": >-
    equivalent: shown is empty only at the file's top level, which is always a mapping (the system and scenario readers parsed it), so this branch never names 'the file'
  "uvmms/study/paths.py:_step: -raise PathError(f\"{path!r}: {shown or 'the file'} is not a mapping, so it has no key {key!r}\") => +raise PathError(f\"{path!r}: {shown or 'THE FILE'} is not a mapping, so it has no key {key!r}\")": >-
    equivalent: shown is empty only at the file's top level, which is always a mapping (the system and scenario readers parsed it), so this branch never names 'the file'
  "uvmms/study/paths.py:put: -parent = get(doc, keys[:-1], path) if len(keys) > 1 else doc => +parent = get(doc, keys[:-1], path) if (len(keys) > 1) or True else doc": >-
    equivalent: read_study looks every path up (paths.get) in the base files before any run is made, so put only writes where a value exists: its checks never fail and their messages are never shown; get(doc, []) is the doc itself
  "uvmms/study/paths.py:put: -parent = get(doc, keys[:-1], path) if len(keys) > 1 else doc => +parent = get(doc, keys[:-1], None) if len(keys) > 1 else doc": >-
    equivalent: read_study looks every path up (paths.get) in the base files before any run is made, so put only writes where a value exists: its checks never fail and their messages are never shown; get(doc, []) is the doc itself
  "uvmms/study/paths.py:put: -parent = get(doc, keys[:-1], path) if len(keys) > 1 else doc => +parent = get(doc, keys[:-1], path) if len(keys) >= 1 else doc": >-
    equivalent: read_study looks every path up (paths.get) in the base files before any run is made, so put only writes where a value exists: its checks never fail and their messages are never shown; get(doc, []) is the doc itself
  "uvmms/study/paths.py:put: -_step(parent, keys[-1], _shown(keys[:-1]), path)  # exists => +_step(parent, keys[-1], None, path)  # exists": >-
    equivalent: read_study looks every path up (paths.get) in the base files before any run is made, so put only writes where a value exists: its checks never fail and their messages are never shown; get(doc, []) is the doc itself
  "uvmms/study/paths.py:put: -_step(parent, keys[-1], _shown(keys[:-1]), path)  # exists => +_step(parent, keys[-1], _shown(keys[:-1]), None)  # exists": >-
    equivalent: read_study looks every path up (paths.get) in the base files before any run is made, so put only writes where a value exists: its checks never fail and their messages are never shown; get(doc, []) is the doc itself
  "uvmms/study/paths.py:put: -_step(parent, keys[-1], _shown(keys[:-1]), path)  # exists => +_step(parent, keys[-1], _shown(keys[:+1]), path)  # exists": >-
    equivalent: read_study looks every path up (paths.get) in the base files before any run is made, so put only writes where a value exists: its checks never fail and their messages are never shown; get(doc, []) is the doc itself
  "uvmms/study/paths.py:put: -_step(parent, keys[-1], _shown(keys[:-1]), path)  # exists => +_step(parent, keys[-1], _shown(keys[:-2]), path)  # exists": >-
    equivalent: read_study looks every path up (paths.get) in the base files before any run is made, so put only writes where a value exists: its checks never fail and their messages are never shown; get(doc, []) is the doc itself
  "uvmms/study/resolve.py:apply: -paths.put(docs[root], keys, value, path) => +paths.put(docs[root], keys, value, None)": >-
    equivalent: read_study looks every path up (paths.get) in the base files before any run is made, so put only writes where a value exists: its checks never fail and their messages are never shown; get(doc, []) is the doc itself
  "uvmms/study/samplers.py:unit_samples: -return qmc.Sobol(d, scramble=True, seed=seed).random(n) => +return qmc.Sobol(d, seed=seed).random(n)": >-
    equivalent: scipy's qmc.Sobol scrambles by default (scramble=True); the test compares with the scrambled sequence
  "uvmms/study/spec.py:run_seed: -return int(np.random.SeedSequence([seed, index]).generate_state(1)[0] % (2 ** 31 - 1)) => +return int(np.random.SeedSequence([seed, index]).generate_state(2)[0] % (2 ** 31 - 1))": >-
    equivalent: SeedSequence.generate_state(n) gives the first n words of one stream, so word 0 of two is word 0 of one (the pinned seeds of test_the_run_seed_mapping_is_pinned hold)
  # --- issue 31, round 7: uvmms/study/metrics.py (272 mutants, tests/test_study_metrics.py)
  "uvmms/study/metrics.py:_depth: -deepest, todo = 0, [(tree, 1)] => +deepest, todo = 1, [(tree, 1)]": >-
    equivalent: the first node popped has depth 1, so the running maximum is at least 1 whatever it starts from
  "uvmms/study/metrics.py:evaluate: -with np.errstate(over=\"raise\", divide=\"raise\", invalid=\"ignore\", under=\"ignore\"): => +with np.errstate(over=\"raise\", divide=\"raise\", invalid=\"ignore\", under=None):": >-
    equivalent: numpy's default for underflow is 'ignore' (None leaves it there), and no caller changes it
  "uvmms/study/metrics.py:evaluate: -with np.errstate(over=\"raise\", divide=\"raise\", invalid=\"ignore\", under=\"ignore\"): => +with np.errstate(over=\"raise\", divide=\"raise\", invalid=\"ignore\", ):": >-
    equivalent: numpy's default for underflow is 'ignore', as stated
  "uvmms/study/metrics.py:evaluate: -v = np.asarray(ev(tree), float) => +v = np.asarray(ev(tree), None)": >-
    equivalent: every value the evaluator makes is float64 already (constants become np.float64, pi is a
    float, the columns are slices of the float64 record, and the functions keep float64)
  "uvmms/study/metrics.py:evaluate: -v = np.asarray(ev(tree), float) => +v = np.asarray(ev(tree), )": >-
    equivalent: float64 already, as for the None dtype
  "uvmms/study/metrics.py:summary_get: -for j in range(i + 1, len(keys)): => +for j in range(len(keys)):": >-
    equivalent: for j < i the joined key is the empty string and for j = i it is the key just found missing;
    neither is in the dict, so the search goes on to j = i + 1 as before
  "uvmms/study/metrics.py:summary_get: -for j in range(i + 1, len(keys)): => +for j in range(i - 1, len(keys)):": >-
    equivalent: j = i - 1 and j = i join the empty string and the missing key, found in no summary dict
  # --- issue 31, round 8: uvmms/study/spec.py, the study file's validation (tests/test_study_spec_exact.py)
  "uvmms/study/spec.py:_parameter: -rd.number(base, where) => +rd.number(base, None)": >-
    equivalent: the problem this call records is replaced at once by the scale message at `where`
    (rd.problems[-1] = (where, ...)); no problem can be at `where` before (its lookup just succeeded), so
    the field the call names is never seen
  "uvmms/study/spec.py:_base_summary: -return set(cols), summarize(cols, [\"1\"] * len(cols), data, sc) => +return set(cols), summarize(cols, [\"XX1XX\"] * len(cols), data, sc)": >-
    equivalent: the units of the record of zeros only label the summary's shape (neither is an angle unit,
    so no value is converted to degrees); a metric must name a number, and a unit field is refused as
    "is '1', not a number" either way
  "uvmms/study/spec.py:read_study: -rd = _Reader(source) => +rd = _Reader(None)": >-
    equivalent: the reader's own source is never read by the study's reader (its messages carry only the
    field; StudyFileError is given `source` directly), and the scenario reader's references, which use
    base_dir, are not read here
  "uvmms/study/spec.py:read_study: -method=method if sampled else None, samples=samples if sampled else 1, seed=seed, => +method=method if sampled else None, samples=samples if (sampled) or True else 1, seed=seed,": >-
    equivalent: a study without a distribution has samples = 1 either way: a sampling mapping (the only
    place a sample count is given) is refused when no parameter has a distribution, so its default 1 is all
    that reaches the Study
  "uvmms/study/spec.py:read_study: -raise StudyFileError(source, rd.problems) => +raise StudyFileError(None, rd.problems)": >-
    equivalent at the last raise only (after the runs are made): read_study has raised before the runs
    whenever a problem was recorded, and the runs add none (their only check, a scaled path's base value,
    was made by _parameter), so this raise is never reached; the same change at the other raises is killed
    (test_study_spec_exact.py names the file in every refusal)
  "uvmms/study/spec.py:read_study: -raise StudyFileError(source, rd.problems) => +raise StudyFileError(source, None)": >-
    equivalent: the last raise (after the runs) is never reached, as for StudyFileError(None, ...)
  "uvmms/study/spec.py:read_study: -raise StudyFileError(source, rd.problems) => +raise StudyFileError(rd.problems)": >-
    equivalent: the last raise (after the runs) is never reached, as for StudyFileError(None, ...)
  "uvmms/study/spec.py:read_study: -raise StudyFileError(source, rd.problems) => +raise StudyFileError(source, )": >-
    equivalent: the last raise (after the runs) is never reached, as for StudyFileError(None, ...)
  # --- issue 31, round 9: the sensor models, single mutants
  "uvmms_sensors/models.py:_wrap: -return (a + np.pi) % (2 * np.pi) - np.pi => +return (a - np.pi) % (2 * np.pi) - np.pi": >-
    equivalent: a - pi and a + pi differ by 2 pi, which the modulo by 2 pi removes; the wrapped headings are the same (to rounding, 1e-16 rad)
  "uvmms_sensors/noise.py:bias_sequence: -if w.shape[0] > 1: => +if w.shape[0] >= 1:": >-
    equivalent: with one sample the filtered slice w[:-1] is empty, and lfilter of an empty input writes nothing into out[1:], which is empty too
  "uvmms_sensors/kinematics.py:link_motion: -zq = np.zeros(nq) => +zq = None": >-
    equivalent: zq is passed only without accelerations (nu_dot None), where forward_kinematics takes an omitted qdd as zeros (its documented default) and computes no accelerations
  # --- issue 31, round 9: the estimator, single mutants
  "uvmms_sensors/ekf.py:Eskf._perturbed: -return (p + dx[SL_DP], v + dx[SL_DV], _quat_mul(Q, _quat_exp(dx[SL_DTH])), b_g + dx[SL_BG], => +return (p + dx[SL_DP], v + dx[SL_DV], _quat_mul(Q, _quat_exp(dx[SL_DTH])), b_g - dx[SL_BG],": >-
    equivalent: the perturbed gyro bias (the tuple's fourth entry) is not passed to the measurement function (hfun(p, v, Q, w) takes entries 0-2 and 4); the bias enters the Jacobian through w = w_m - b_g, which is right
  # --- issue 31, round 9: summary_record.py, single mutants
  "uvmms/summary_record.py:peaks_of_outputs: -return None if r is None else (*r, \"rows\", None) => +return None if r is None else (*r, \"XXrowsXX\", None)": >-
    equivalent: the basis tag is only compared with "control" (basis() names anything else "recorded rows only"), so any other string gives the same text
  "uvmms/summary_record.py:peaks_of_outputs: -return None if r is None else (*r, \"rows\", None) => +return None if r is None else (*r, \"ROWS\", None)": >-
    equivalent: the basis tag is only compared with "control" (basis() names anything else "recorded rows only"), so any other string gives the same text
  # --- issue 31, round 9: scenario_spec.py, single mutants
  "uvmms_control/scenario_spec.py:ArmControlSpec.static_torque: -return GravityFeedforward(model, self.index).torque(x0[SL_Q], x0[sl_q(0, sl.start, sl.stop)]) => +return GravityFeedforward(model, self.index).torque(x0[SL_Q], x0[sl_q(None, sl.start, sl.stop)])": >-
    equivalent: sl_q's first argument (the joint count) is read only when no stop is given; with the arm's start and stop the slice is the same
  "uvmms_control/scenario_spec.py:ArmControlSpec.static_torque: -return GravityFeedforward(model, self.index).torque(x0[SL_Q], x0[sl_q(0, sl.start, sl.stop)]) => +return GravityFeedforward(model, self.index).torque(x0[SL_Q], x0[sl_q(1, sl.start, sl.stop)])": >-
    equivalent: sl_q's first argument (the joint count) is read only when no stop is given; with the arm's start and stop the slice is the same
  # the summary's record, windows and peaks moved to uvmms/summary_record.py (the same code): the verdicts, keyed there
  "uvmms/summary_record.py:Record.__init__: -self.data = d.reshape(1, -1) if d.ndim == 1 else d => +self.data = d.reshape(1, -2) if d.ndim == 1 else d": >-
    equivalent: numpy takes any negative size in reshape as the one inferred dimension (measured: np.zeros(6).reshape(1, -2).shape == (1, 6))
  "uvmms/summary_record.py:Record.joint_reference: -if not arm_spec.control.task_space and arm_spec.joint_reference is not None: => +if not arm_spec.control.task_space or arm_spec.joint_reference is not None:": >-
    equivalent: only a task arm has control.task_space, and the reader never gives a task arm a joint_reference (joint and hold arms have one), so 'and' and 'or' agree for every arm a scenario can hold
  "uvmms/summary_record.py:Record.mask: -return (self.t >= a - 1e-12) & (self.t <= b + 1e-12) => +return (self.t > a - 1e-12) & (self.t <= b + 1e-12)": >-
    equivalent: the comparison has a 1e-12 s slack, so > and >= (< and <=) differ only for a sample exactly 1e-12 s from the edge, which no recorded grid (steps of 1e-6 s or more) holds
  "uvmms/summary_record.py:Record.mask: -return (self.t >= a - 1e-12) & (self.t <= b + 1e-12) => +return (self.t >= a - 1e-12) & (self.t < b + 1e-12)": >-
    equivalent: the comparison has a 1e-12 s slack, so > and >= (< and <=) differ only for a sample exactly 1e-12 s from the edge, which no recorded grid (steps of 1e-6 s or more) holds
  "uvmms/summary_record.py:_arm_label: -parts.append(f\"{j} ({who})\" if j != \"task\" else f\"task ({who})\") => +parts.append(f\"{j} ({who})\" if (j != \"task\") or True else f\"task ({who})\")": >-
    equivalent: for j == 'task' both branches give the same text, 'task (<arms>)'
  "uvmms/summary_record.py:_arm_label: -parts.append(f\"{j} ({who})\" if j != \"task\" else f\"task ({who})\") => +parts.append(f\"{j} ({who})\" if j != \"XXtaskXX\" else f\"task ({who})\")": >-
    equivalent: for j == 'task' both branches give the same text, 'task (<arms>)'
  "uvmms/summary_record.py:_arm_label: -parts.append(f\"{j} ({who})\" if j != \"task\" else f\"task ({who})\") => +parts.append(f\"{j} ({who})\" if j != \"TASK\" else f\"task ({who})\")": >-
    equivalent: for j == 'task' both branches give the same text, 'task (<arms>)'
  "uvmms/summary_record.py:_controlled_dofs: -return [d for d, on in zip(VEHICLE_DOFS, np.asarray(vc.dof_mask, bool)) if on] => +return [d for d, on in zip(VEHICLE_DOFS, np.asarray(vc.dof_mask, None)) if on]": >-
    equivalent: dof_mask is already a bool array (VehicleControlSpec from the reader); asarray without a dtype keeps its truth values
  "uvmms/summary_record.py:_controlled_dofs: -return [d for d, on in zip(VEHICLE_DOFS, np.asarray(vc.dof_mask, bool)) if on] => +return [d for d, on in zip(VEHICLE_DOFS, np.asarray(vc.dof_mask, )) if on]": >-
    equivalent: dof_mask is already a bool array (VehicleControlSpec from the reader); asarray without a dtype keeps its truth values
  "uvmms/summary_record.py:active_windows: -if not t1 > t0: => +if not t1 >= t0:": >-
    equivalent: with t1 == t0 the edges are {t0} and the loop over consecutive edges runs zero times: [] either way
  "uvmms/summary_record.py:active_windows: -edges = sorted({t0, t1, *(float(b) for b in ref.breakpoints() if t0 < b < t1)}) => +edges = sorted({t0, t1, *(float(b) for b in ref.breakpoints() if t0 <= b < t1)})": >-
    equivalent: t0 and t1 are in the set of edges already; a breakpoint equal to either adds nothing
  "uvmms/summary_record.py:active_windows: -edges = sorted({t0, t1, *(float(b) for b in ref.breakpoints() if t0 < b < t1)}) => +edges = sorted({t0, t1, *(float(b) for b in ref.breakpoints() if t0 < b <= t1)})": >-
    equivalent: t0 and t1 are in the set of edges already; a breakpoint equal to either adds nothing
  "uvmms/summary_record.py:active_windows: -ts = np.linspace(a, b, _PROBES + 2)[1:-1] => +ts = np.linspace(a, b, )[1:-1]": >-
    equivalent: the probes are a resolution; between breakpoints every reference type (sine, cosine, ramp, wrapped ramp, constant, sequences and tables of them) is analytic on the piece, so one that varies varies at any 60-odd interior probes and has a non-zero rate there
  "uvmms/summary_record.py:active_windows: -ts = np.linspace(a, b, _PROBES + 2)[1:-1] => +ts = np.linspace(a, b, _PROBES - 2)[1:-1]": >-
    equivalent: the probes are a resolution; between breakpoints every reference type (sine, cosine, ramp, wrapped ramp, constant, sequences and tables of them) is analytic on the piece, so one that varies varies at any 60-odd interior probes and has a non-zero rate there
  "uvmms/summary_record.py:active_windows: -ts = np.linspace(a, b, _PROBES + 2)[1:-1] => +ts = np.linspace(a, b, _PROBES + 3)[1:-1]": >-
    equivalent: the probes are a resolution; between breakpoints every reference type (sine, cosine, ramp, wrapped ramp, constant, sequences and tables of them) is analytic on the piece, so one that varies varies at any 60-odd interior probes and has a non-zero rate there
  "uvmms/summary_record.py:active_windows: -ts = np.linspace(a, b, _PROBES + 2)[1:-1] => +ts = np.linspace(a, b, _PROBES + 2)[2:-1]": >-
    equivalent: the probes are a resolution; between breakpoints every reference type (sine, cosine, ramp, wrapped ramp, constant, sequences and tables of them) is analytic on the piece, so one that varies varies at any 60-odd interior probes and has a non-zero rate there
  "uvmms/summary_record.py:active_windows: -ts = np.linspace(a, b, _PROBES + 2)[1:-1] => +ts = np.linspace(a, b, _PROBES + 2)[1:-2]": >-
    equivalent: the probes are a resolution; between breakpoints every reference type (sine, cosine, ramp, wrapped ramp, constant, sequences and tables of them) is analytic on the piece, so one that varies varies at any 60-odd interior probes and has a non-zero rate there
  "uvmms/summary_record.py:active_windows: -if np.ptp(vals) > 0.0 or np.any(rates != 0.0): => +if np.ptp(vals) > 0.0 and np.any(rates != 0.0):": >-
    equivalent: within a piece each reference type varies exactly where its rate is non-zero (the rate is the value's derivative; test_references.py checks it numerically), so the value test and the rate test agree and either alone decides
  "uvmms/summary_record.py:active_windows: -if np.ptp(vals) > 0.0 or np.any(rates != 0.0): => +if np.ptp(vals) > 1.0 or np.any(rates != 0.0):": >-
    equivalent: within a piece each reference type varies exactly where its rate is non-zero (the rate is the value's derivative; test_references.py checks it numerically), so the value test and the rate test agree and either alone decides
  "uvmms/summary_record.py:active_windows: -if np.ptp(vals) > 0.0 or np.any(rates != 0.0): => +if np.ptp(vals) > 0.0 or np.any(None):": >-
    equivalent: within a piece each reference type varies exactly where its rate is non-zero (the rate is the value's derivative; test_references.py checks it numerically), so the value test and the rate test agree and either alone decides
  "uvmms/summary_record.py:active_windows: -if out and abs(out[-1][1] - a) <= 1e-12: => +if out and abs(out[-1][1] - a) < 1e-12:": >-
    equivalent: adjacent pieces share the very same edge value (one float from the sorted edge list), so the difference is exactly 0
  "uvmms/summary_record.py:arm_motion_windows: -moving = sorted({who for s, e, who in spans if s <= mid <= e}) => +moving = sorted({who for s, e, who in spans if s < mid <= e})": >-
    equivalent: mid is the midpoint of two consecutive distinct edges and every span's ends are edges, so mid never equals a span's start or end
  "uvmms/summary_record.py:arm_motion_windows: -moving = sorted({who for s, e, who in spans if s <= mid <= e}) => +moving = sorted({who for s, e, who in spans if s <= mid < e})": >-
    equivalent: mid is the midpoint of two consecutive distinct edges and every span's ends are edges, so mid never equals a span's start or end
  "uvmms/summary_record.py:arm_motion_windows: -if out and out[-1][\"moving\"] == moving and abs(out[-1][\"end\"] - a) <= 1e-12: => +if out and out[-1][\"moving\"] != moving and abs(out[-1][\"end\"] - a) <= 1e-12:": >-
    killed by test_summary_sections.py::test_adjacent_arm_windows_with_different_joints_stay_apart (written after this run: two touching windows of different joints stay apart)
  "uvmms/summary_record.py:arm_motion_windows: -if out and out[-1][\"moving\"] == moving and abs(out[-1][\"end\"] - a) <= 1e-12: => +if out and out[-1][\"moving\"] == moving and abs(None) <= 1e-12:": >-
    equivalent (the merge is never reached): two consecutive elementary windows have the same moving set only where one (arm, joint) span ends and another span of the same (arm, joint) begins, and active_windows has already merged those into one span
  "uvmms/summary_record.py:arm_motion_windows: -if out and out[-1][\"moving\"] == moving and abs(out[-1][\"end\"] - a) <= 1e-12: => +if out and out[-1][\"moving\"] == moving and abs(out[-1][\"end\"] + a) <= 1e-12:": >-
    equivalent (the merge is never reached): two consecutive elementary windows have the same moving set only where one (arm, joint) span ends and another span of the same (arm, joint) begins, and active_windows has already merged those into one span
  "uvmms/summary_record.py:arm_motion_windows: -if out and out[-1][\"moving\"] == moving and abs(out[-1][\"end\"] - a) <= 1e-12: => +if out and out[-1][\"moving\"] == moving and abs(out[+1][\"end\"] - a) <= 1e-12:": >-
    equivalent (the merge is never reached): two consecutive elementary windows have the same moving set only where one (arm, joint) span ends and another span of the same (arm, joint) begins, and active_windows has already merged those into one span
  "uvmms/summary_record.py:arm_motion_windows: -if out and out[-1][\"moving\"] == moving and abs(out[-1][\"end\"] - a) <= 1e-12: => +if out and out[-1][\"moving\"] == moving and abs(out[-2][\"end\"] - a) <= 1e-12:": >-
    equivalent (the merge is never reached): two consecutive elementary windows have the same moving set only where one (arm, joint) span ends and another span of the same (arm, joint) begins, and active_windows has already merged those into one span
  "uvmms/summary_record.py:arm_motion_windows: -if out and out[-1][\"moving\"] == moving and abs(out[-1][\"end\"] - a) <= 1e-12: => +if out and out[-1][\"moving\"] == moving and abs(out[-1][\"XXendXX\"] - a) <= 1e-12:": >-
    equivalent (the merge is never reached): two consecutive elementary windows have the same moving set only where one (arm, joint) span ends and another span of the same (arm, joint) begins, and active_windows has already merged those into one span
  "uvmms/summary_record.py:arm_motion_windows: -if out and out[-1][\"moving\"] == moving and abs(out[-1][\"end\"] - a) <= 1e-12: => +if out and out[-1][\"moving\"] == moving and abs(out[-1][\"END\"] - a) <= 1e-12:": >-
    equivalent (the merge is never reached): two consecutive elementary windows have the same moving set only where one (arm, joint) span ends and another span of the same (arm, joint) begins, and active_windows has already merged those into one span
  "uvmms/summary_record.py:arm_motion_windows: -if out and out[-1][\"moving\"] == moving and abs(out[-1][\"end\"] - a) <= 1e-12: => +if out and out[-1][\"moving\"] == moving and abs(out[-1][\"end\"] - a) < 1e-12:": >-
    equivalent (the merge is never reached): two consecutive elementary windows have the same moving set only where one (arm, joint) span ends and another span of the same (arm, joint) begins, and active_windows has already merged those into one span
  "uvmms/summary_record.py:arm_motion_windows: -if out and out[-1][\"moving\"] == moving and abs(out[-1][\"end\"] - a) <= 1e-12: => +if out and out[-1][\"moving\"] == moving and abs(out[-1][\"end\"] - a) <= 1.000000000001:": >-
    equivalent (the merge is never reached): two consecutive elementary windows have the same moving set only where one (arm, joint) span ends and another span of the same (arm, joint) begins, and active_windows has already merged those into one span
  "uvmms/summary_record.py:arm_motion_windows: -out[-1][\"end\"] = b => +out[-1][\"end\"] = None": >-
    equivalent (the merge is never reached): two consecutive elementary windows have the same moving set only where one (arm, joint) span ends and another span of the same (arm, joint) begins, and active_windows has already merged those into one span
  "uvmms/summary_record.py:arm_motion_windows: -out[-1][\"end\"] = b => +out[+1][\"end\"] = b": >-
    equivalent (the merge is never reached): two consecutive elementary windows have the same moving set only where one (arm, joint) span ends and another span of the same (arm, joint) begins, and active_windows has already merged those into one span
  "uvmms/summary_record.py:arm_motion_windows: -out[-1][\"end\"] = b => +out[-2][\"end\"] = b": >-
    equivalent (the merge is never reached): two consecutive elementary windows have the same moving set only where one (arm, joint) span ends and another span of the same (arm, joint) begins, and active_windows has already merged those into one span
  "uvmms/summary_record.py:arm_motion_windows: -out[-1][\"end\"] = b => +out[-1][\"XXendXX\"] = b": >-
    equivalent (the merge is never reached): two consecutive elementary windows have the same moving set only where one (arm, joint) span ends and another span of the same (arm, joint) begins, and active_windows has already merged those into one span
  "uvmms/summary_record.py:arm_motion_windows: -out[-1][\"end\"] = b => +out[-1][\"END\"] = b": >-
    equivalent (the merge is never reached): two consecutive elementary windows have the same moving set only where one (arm, joint) span ends and another span of the same (arm, joint) begins, and active_windows has already merged those into one span
  "uvmms/summary_record.py:output_peaks: -return float(v[i]), float(rec.t[i]), int(len(v)), \"rows\", None => +return float(v[i]), float(rec.t[i]), int(len(v)), \"XXrowsXX\", None": >-
    equivalent: the kind is only compared with 'control' (basis()); any other string reads as recorded rows
  "uvmms/summary_record.py:output_peaks: -return float(v[i]), float(rec.t[i]), int(len(v)), \"rows\", None => +return float(v[i]), float(rec.t[i]), int(len(v)), \"ROWS\", None": >-
    equivalent: the kind is only compared with 'control' (basis()); any other string reads as recorded rows
  "uvmms/summary_record.py:wrap: -w = np.mod(np.asarray(a, float) + math.pi, 2.0 * math.pi) => +w = np.mod(np.asarray(a, float) - math.pi, 2.0 * math.pi)": >-
    equivalent: (a - pi) mod 2 pi = (a + pi) mod 2 pi; the results differ by rounding only (test_summary_sections.py::test_wrap_maps_onto_minus_pi_exclusive_to_pi_inclusive, to 1e-15 rad)
  "uvmms/summary_record.py:wrap: -w = np.mod(np.asarray(a, float) + math.pi, 2.0 * math.pi) => +w = np.mod(np.asarray(a, None) + math.pi, 2.0 * math.pi)": >-
    equivalent: an integer array plus pi is a float array, so the conversion happens one step later with the same values
  "uvmms/summary_record.py:wrap: -w = np.mod(np.asarray(a, float) + math.pi, 2.0 * math.pi) => +w = np.mod(np.asarray(a, ) + math.pi, 2.0 * math.pi)": >-
    equivalent: an integer array plus pi is a float array, so the conversion happens one step later with the same values
