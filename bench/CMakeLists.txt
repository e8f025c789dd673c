# Google Benchmark micro-benchmarks, added per module
