"""leash report generator: reads a results folder (summary.json + runs/) and writes DIR/report/.

Modules:
  results  -- loading and validating the results folder (summary.json, run.json, per-run CSVs)
  metrics  -- metric metadata (unit, better direction) and number formatting
  tables   -- metric tables, the paper comparison, the generated "honest statements"
  figures  -- matplotlib (Agg) figures written as PNG
  page     -- HTML assembly (self-contained apart from the PNGs)
"""

SUPPORTED_SCHEMA_VERSIONS = (1,)
