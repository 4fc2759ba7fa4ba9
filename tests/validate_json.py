"""Validates JSON files against a JSON Schema: validate_json.py SCHEMA FILE...

Exit 0 when every file is valid; otherwise prints each error with the file
and the JSON path, and exits 1.
"""
import json
import sys

import jsonschema


def main(argv):
    schema = json.load(open(argv[1]))
    validator = jsonschema.Draft202012Validator(schema)
    bad = 0
    for path in argv[2:]:
        for error in validator.iter_errors(json.load(open(path))):
            where = "/" + "/".join(str(p) for p in error.absolute_path)
            print(f"{path}: {where}: {error.message}")
            bad += 1
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
