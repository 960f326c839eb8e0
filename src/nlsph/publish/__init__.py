"""Publishing: the summary, the claims, the README blocks, the report and the review of two runs."""
