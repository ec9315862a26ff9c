# Fast roll preset: the paper's roll claim on the +20 deg step of the paper scenario
# (2 % settling <= 0.6 s, overshoot <= 2 %, no servo at its rate limit > 50 ms).
# fcs_sim --preset fast_roll; a node: --preset fast_roll (it takes the entries for its
# own files); a node set: these lines under the controller's params:.
# Measured (README "Fast roll preset", docs/presets.md): paper step 0.585 s, 1.09 %,
# 0 ms (default 0.645 s, 0.26 %, 0 ms); Monte Carlo 1000 runs 100 % stable, settle
# p95 1.05 s (default 0.72 s): faster on the paper's plant, slower in the campaign's
# weak-roll corner (Cl -30 % at 19 m/s).
description: >-
  Command filter 1 natural frequency 8 -> 9 rad/s (all three channels): the +20 deg roll step
  settles in 0.585 s instead of 0.645 s with 1.1 % overshoot and no servo at its rate limit. Costs:
  more overshoot (0.3 -> 1.1 % on the paper plant; Monte Carlo p95 2.5 -> 7.8 %) and a slower
  Monte Carlo tail (settle p95 0.72 -> 1.05 s); surface activity and noise sensitivity after
  12 s unchanged within 2 %.
params:
  - controller.filter1.wn_radps=9
