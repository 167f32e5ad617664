#!/usr/bin/env python3
"""Validates the flight log's JSON messages against their JSON Schemas with an independent
implementation (python3-jsonschema, Draft 2020-12). DIR holds NAME.schema.json, NAME.good.jsonl
(every line must validate) and NAME.bad.jsonl (every line must not). Prints one line per type
and exits 1 on the first surprise."""
import json
import pathlib
import sys

import jsonschema

folder = pathlib.Path(sys.argv[1])
types = 0
for schema_file in sorted(folder.glob("*.schema.json")):
    name = schema_file.name[: -len(".schema.json")]
    schema = json.loads(schema_file.read_text())
    jsonschema.Draft202012Validator.check_schema(schema)
    validator = jsonschema.Draft202012Validator(schema)
    good = bad = 0
    for line in (folder / f"{name}.good.jsonl").read_text().splitlines():
        errors = list(validator.iter_errors(json.loads(line)))
        if errors:
            print(f"{name}: a good message is refused: {errors[0].message}\n{line[:300]}")
            sys.exit(1)
        good += 1
    bad_file = folder / f"{name}.bad.jsonl"
    if bad_file.exists():
        for line in bad_file.read_text().splitlines():
            if validator.is_valid(json.loads(line)):
                print(f"{name}: a bad message is accepted:\n{line[:300]}")
                sys.exit(1)
            bad += 1
    print(f"{name}: {good} good accepted, {bad} bad refused")
    types += 1
print(f"{types} schemas")
sys.exit(0 if types > 0 else 1)
