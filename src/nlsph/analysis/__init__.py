"""Analysis: results into orders, verdicts, timings; the figures' shared style and helpers."""
