#!/usr/bin/env python3
"""Checks scenes/scene.schema.json against the scenes softvs ships and the bad-input corpus:
every shipped scene must validate; each bad file listed in SCHEMA_CATCHES must not; every program a
shipped scene names must be one that `softvs programs` lists (the schema takes any name: programs are
registered, by softvs and by its users, not listed in it). (Semantic errors such as near >= far are softvs's
own checks, which the schema cannot express; cli_test covers those.)

usage: check_schema.py SOURCE_DIR SOFTVS_BINARY"""
import glob
import json
import os
import subprocess
import sys

import jsonschema

SCHEMA_CATCHES = [
    "unknown_key.json", "wrong_type.json", "zero_size.json", "no_objects.json",
    "bad_segments.json", "unknown_mesh.json", "matrix_and_scale.json", "negative_colour.json",
    "scene_mesh_and_gltf.json", "scene_camera_and_cameras.json", "bad_quads_order.json",
    "lights_cone_on_point.json", "lights_spot_without_direction.json",
]

src, binary = sys.argv[1], sys.argv[2]
schema = json.load(open(os.path.join(src, "scenes", "scene.schema.json")))
jsonschema.Draft202012Validator.check_schema(schema)
validator = jsonschema.Draft202012Validator(schema)
failures = passed = 0

for path in sorted(glob.glob(os.path.join(src, "scenes", "**", "*.json"), recursive=True)):
    if path.endswith("scene.schema.json"):
        continue
    errors = list(validator.iter_errors(json.load(open(path))))
    if errors:
        failures += 1
        print(f"FAIL {path}: {errors[0].message} at {'/'.join(map(str, errors[0].absolute_path))}")
    else:
        passed += 1

for name in SCHEMA_CATCHES:
    path = os.path.join(src, "tests", "bad_input", name)
    if validator.is_valid(json.load(open(path))):
        failures += 1
        print(f"FAIL {path}: the schema accepts it, softvs rejects it")
    else:
        passed += 1

listed = [line.split(" ")[0] for line in subprocess.run([binary, "programs"], capture_output=True, text=True,
                                                        check=True).stdout.splitlines() if not line.startswith(" ")]
for path in sorted(glob.glob(os.path.join(src, "scenes", "*.json"))):
    if path.endswith("scene.schema.json"):
        continue
    for obj in json.load(open(path)).get("objects", []):
        if obj.get("program", "lambert_wit") not in listed:
            failures += 1
            print(f"FAIL {path}: program {obj['program']} is not one of {listed}")
unknown = json.load(open(os.path.join(src, "tests", "bad_input", "unknown_program.json")))
if all(obj.get("program") in listed for obj in unknown["objects"]):
    failures += 1
    print("FAIL unknown_program.json names a program softvs has")
else:
    passed += 1

print(f"{passed} passed, {failures} failed")
sys.exit(1 if failures else 0)
