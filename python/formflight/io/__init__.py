"""Results on disk: tables (Parquet, CSV), JSON summaries and manifests, CCSDS OEM."""
