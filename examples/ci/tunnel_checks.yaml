# A synthetic-tunnel check for another project's CI (docs/ci_recipe.md):
#   tunnelsim check tunnel_checks.yaml --out out/tunnel_checks --junit tunnel_checks.xml
# exits 0 when every check passes, 1 when one fails, 2 on bad input.
batch: tunnel_batch.yaml
checks:
  - name: yours_within_3_percent_on_the_lit_floor
    estimator: yours
    metric: abs_error_pct
    max: 3.0
  - name: the_flow_is_valid_on_the_lit_floor
    metric: valid_readout_fraction
    min: 0.95
