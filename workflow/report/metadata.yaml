# The report's landing page (snakemake --report-metadata, set in profiles/default): with
# any entry here it opens on workflow.rst and these figures instead of the rule graph,
# which keeps its own page (Workflow). Values are computed from the archive (yte "?").
"Fitted series in the archive": ?sum(1 for _ in open("results/summary.csv")) - 1
