#!/usr/bin/python3
"""Validates JSON files against a JSON Schema (draft 2020-12 or draft-07, from its "$schema").

Usage: validate_json.py SCHEMA FILE...

Prints one line per error ("FILE: /json/pointer: message") and exits 0 if every file is valid,
1 if any file is invalid or unreadable, 2 on a usage error or an invalid schema. Run it with
/usr/bin/python3 (Debian's python3-jsonschema).
"""

import json
import sys

import jsonschema


def main(argv):
    if len(argv) < 3:
        print("usage: validate_json.py SCHEMA FILE...", file=sys.stderr)
        return 2
    try:
        with open(argv[1], encoding="utf-8") as f:
            schema = json.load(f)
        cls = jsonschema.validators.validator_for(schema)
        cls.check_schema(schema)
    except (OSError, ValueError, jsonschema.exceptions.SchemaError) as e:
        print(f"{argv[1]}: invalid schema: {e}".splitlines()[0], file=sys.stderr)
        return 2
    validator = cls(schema)
    failed = False
    for path in argv[2:]:
        try:
            with open(path, encoding="utf-8") as f:
                doc = json.load(f)
        except (OSError, ValueError) as e:
            print(f"{path}: cannot read: {e}")
            failed = True
            continue
        errors = sorted(validator.iter_errors(doc), key=lambda e: [str(p) for p in e.absolute_path])
        for err in errors:
            pointer = "/" + "/".join(str(p) for p in err.absolute_path)
            print(f"{path}: {pointer}: {err.message}")
        failed = failed or bool(errors)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
