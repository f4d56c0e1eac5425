# Placeholder until the benchmark is added.
