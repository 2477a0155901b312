"""Results and their reading: RunResult, metrics, walker measures, figures, the report."""
