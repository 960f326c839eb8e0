"""The job runner: makes jobs start fast; switched off (NLSPH_JOBSERVER=0) it changes no result.

Nothing here enters a result's code hash (nlsph.pipeline.codehash)."""
