"""hapsal.io: canonical raw schema, importers (Parquet/CSV/.mat), validation, atomic writes."""

from hapsal.io.atomic import write_csv, write_json, write_parquet
from hapsal.io.readers import load_trial
from hapsal.io.schema import HapsalInputError

__all__ = ["HapsalInputError", "load_trial", "write_csv", "write_json", "write_parquet"]
