"""`snakemake --report` on an archive without Snakemake's run records says so once."""

import logging

from nlsph.pipeline.runner.patches import quiet_missing_metadata


def test_missing_metadata_warnings_become_one_line(caplog):
    log = logging.getLogger("snakemake.logging")
    f = quiet_missing_metadata()
    try:
        with caplog.at_level(logging.WARNING, logger="snakemake.logging"):
            for i in range(5):
                log.warning("Missing metadata for file results/x%d.nc. Maybe metadata was deleted", i)
            log.warning("File results/y.nc marked for report but does not exist.")
    finally:
        log.removeFilter(f)
    messages = [r.getMessage() for r in caplog.records]
    assert f.dropped == 5
    assert len(messages) == 2
    assert "run records" in messages[0] and "Missing metadata" not in messages[0]
    assert messages[1].startswith("File results/y.nc")      # other warnings pass unchanged


def test_a_dry_runs_list_of_rules_without_run_records_becomes_one_line(caplog):
    log = logging.getLogger("snakemake.logging")
    f = quiet_missing_metadata()
    try:
        with caplog.at_level(logging.INFO, logger="snakemake.logging"):
            log.info("143 jobs have missing provenance/metadata so that it in part cannot be used to "
                     "trigger re-runs.\nRules with missing metadata: a b c")
    finally:
        log.removeFilter(f)
    (msg,) = [r.getMessage() for r in caplog.records]
    assert msg.startswith("143 jobs have no Snakemake run records") and "Rules with" not in msg
