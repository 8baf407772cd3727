# The runs a project's CI flies on every commit (examples/ci/tunnel_checks.yaml holds them to
# bounds): the installed harness's lit concrete floor, 3 m at 0.5 m/s, two seeds, with the
# project's own estimator beside the built-ins. Here that estimator is the installed Python
# example; point its command at your program. Paths are those the Debian package installs.
base: /usr/share/tunnelsim/configs/floor_leds.yaml
overrides:
  trajectory.distance_m: 3.0
  estimators.external.yours: {command: [/usr/bin/python3, /usr/share/tunnelsim/examples/python/standard.py]}
matrix:
  - name: seed
    key: seed
    values: [1, 2]
table: {rows: seed, columns: seed}
