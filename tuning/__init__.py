"""Gain tuning (PSO, Harmony Search) over any Executor; knows nothing of Drake."""
