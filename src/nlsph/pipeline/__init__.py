"""The pipeline: registries into jobs, configs, code hashes, freshness, result files and their provenance."""
