# Fast roll preset: the paper's roll claim on the +20 deg step of the paper scenario
# (2 % settling <= 0.6 s, overshoot <= 2 %, no servo at its rate limit > 50 ms).
# fcs_sim --preset fast_roll; a node: --preset fast_roll (it takes the entries for its
# own files); a node set: these lines under the controller's params:.
# Measured (docs/presets.md): paper step 0.595 s, 0.95 %, 0 ms (default 0.645 s,
# 0.26 %, 0 ms); Monte Carlo 1000 runs 100 % stable, settle p95 0.83 s (default 0.72 s).
description: >-
  Command filter 1 natural frequency 8 -> 9 rad/s (all three channels) and the roll TDC gain
  g2bar 60 -> 50 rad/s^2 per rad: the +20 deg roll step settles in 0.595 s instead of 0.645 s with
  0.95 % overshoot and no servo at its rate limit. Costs: aileron rate RMS after 12 s 69 -> 78 deg/s
  (+13 %, noise reaches the aileron through the smaller g2bar); more overshoot in the Monte Carlo
  (p95 2.5 -> 5.5 %) and a slower tail (settle p95 0.72 -> 0.83 s).
params:
  - controller.filter1.wn_radps=9
  - controller.g2bar_radps2_per_rad=[50, -30, -30]
