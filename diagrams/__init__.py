"""Paper setups as Drake diagrams, the run API, metrics, plots, report and the CLI."""
