# Benchmarks are added by the benchmark issue.
