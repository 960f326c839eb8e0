"""`snakemake --report` on an archive without Snakemake's run records says so once."""

import logging

from nlsph.publish.report import quiet_missing_metadata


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
