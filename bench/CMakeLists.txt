# Benchmarks (JSON output, run by hand or by a script; not part of the test suite). The photo,
# texture, animation and range-scan benchmarks arrive with their stages.
