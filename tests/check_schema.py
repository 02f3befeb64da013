#!/usr/bin/python3
"""Every kind of JSON curvefold writes, validated against docs/schema/curvefold.schema.json with
python3-jsonschema (Draft 2020-12): each document against the whole schema and against the
definition of its own kind ($defs/KIND), so that a document cannot pass as another kind.  The
kinds: energy --json of a crease, a structure, a Miura vertex, a loop vertex and a loop cell;
check --json of each; the errors of energy/check --json (a state that does not fold, a bad key, a
missing file, a structure that does not close, a vertex that cannot close); scan.json; path.json of
an optimised path, the file's motion, a quasi-static actuation and a path over keys; design.json
of a crease and of a structure.  Then documents that break the schema (the structure tiles as
numbers, as before the schema; no schema_version; a wrong exit code) must fail: the check can
fail.

usage: check_schema.py CURVEFOLD PROBLEMS_DIR SCHEMA"""
import json, os, subprocess, sys, tempfile

import jsonschema

cli, pdir, schema_path = sys.argv[1], sys.argv[2], sys.argv[3]
schema = json.load(open(schema_path))
jsonschema.Draft202012Validator.check_schema(schema)
fails, checked = [], 0


def kind_validator(kind):
    sub = {"$schema": schema["$schema"], "$defs": schema["$defs"], "$ref": "#/$defs/" + kind}
    return jsonschema.Draft202012Validator(sub)


whole = jsonschema.Draft202012Validator(schema)


def validate(doc, kind, what):
    global checked
    checked += 1
    errs = [e.message for e in whole.iter_errors(doc)] + [e.message for e in kind_validator(kind).iter_errors(doc)]
    if errs:
        fails.append('%s (%s): %s' % (what, kind, '; '.join(errs[:3])))


def run(*args):
    return subprocess.run([cli] + list(args), capture_output=True, text=True)


def stdout_json(kind, what, *args, rc=0):
    p = run(*args)
    if p.returncode != rc:
        fails.append('%s: exit %d, expected %d: %s' % (what, p.returncode, rc, p.stderr.strip()[:300]))
        return None
    try:
        doc = json.loads(p.stdout)
    except ValueError as e:
        fails.append('%s: stdout is not JSON (%s): %r' % (what, e, p.stdout[:200]))
        return None
    validate(doc, kind, what)
    return doc


P = lambda f: os.path.join(pdir, f)
for f, kind in [('annulus.yaml', 'energy_crease'), ('wavy.yaml', 'energy_crease'), ('translation.yaml', 'energy_structure'),
                ('rotation-cone.yaml', 'energy_structure'), ('helical.yaml', 'energy_structure'),
                ('miura-vertex.yaml', 'energy_vertex'), ('miura-loops.yaml', 'energy_vertex'),
                ('miura-cell.yaml', 'energy_vertex')]:
    d = stdout_json(kind, 'energy --json ' + f, 'energy', P(f), '--json')
    if d is not None and abs(sum(t['energy'] for t in d['tiles']) - d['total']) > 1e-12 * abs(d['total']):
        fails.append('energy --json %s: the tiles do not add up to the total' % f)
    stdout_json('check', 'check --json ' + f, 'check', P(f), '--json')
stdout_json('error', 'a state that does not fold', 'energy', P('annulus.yaml'), '--json', '--set', 'crease.folded.kappa=0.5', rc=3)
stdout_json('error', 'an unknown key', 'energy', P('annulus.yaml'), '--json', '--set', 'crease.folded.nope=1', rc=2)
stdout_json('error', 'a missing file', 'check', '/nonexistent/p.yaml', '--json', rc=2)
stdout_json('error', 'a structure that does not close', 'energy', P('translation.yaml'), '--json', '--set',
            'structure.cell.s=[0,1e9]', rc=3)
stdout_json('error', 'a vertex that cannot close', 'energy', P('miura-vertex.yaml'), '--json', '--set',
            'vertex.creases.1.direction=3', rc=2)

with tempfile.TemporaryDirectory() as T:
    def file_json(kind, what, name, *args):
        out = os.path.join(T, what.replace(' ', '_'))
        p = run(*(list(args) + ['--out', out]))
        if p.returncode != 0:
            fails.append('%s: exit %d: %s' % (what, p.returncode, p.stderr.strip()[:300]))
            return None
        doc = json.load(open(os.path.join(out, name)))
        validate(doc, kind, what)
        return doc

    file_json('scan', 'scan', 'scan.json', 'scan', P('annulus.yaml'), '--x', 't=0:1:5', '--quiet')
    file_json('scan', 'scan 2d', 'scan.json', 'scan', P('annulus.yaml'), '--x', 'crease.folded.kappa=1:2:5', '--y',
              'crease.folded.tau=-1:1:4', '--quiet', '--no-plots')
    d = file_json('path', 'path optimised', 'path.json', 'path', P('annulus.yaml'), '--set', 'crease.folded.tau=0.8',
                  '--images', '4', '--frames', '0')
    if d is not None and d['kind'] != 'optimised':
        fails.append('path optimised: kind %r' % d['kind'])
    file_json('path', 'path fixed', 'path.json', 'path', P('annulus.yaml'), '--fixed', '--frames', '0')
    file_json('path', 'path quasi-static', 'path.json', 'path', P('annulus.yaml'), '--quasistatic', '5', '--frames', '0')
    d = file_json('path', 'path over keys', 'path.json', 'path', P('rotation-fan.yaml'), '--key', 'structure.alpha=0.55:1.8',
                  '--grid', '21', '--frames', '0')
    if d is not None and (d['objective_value'] != d['value'] or d['peak_energy'] != d['peak']):
        fails.append('path over keys: objective_value/peak_energy differ from their old names value/peak')
    file_json('design', 'design crease', 'design.json', 'design', P('two-branches.yaml'))
    file_json('design', 'design structure', 'design.json', 'design', P('rotation.yaml'), '--goal', 'stiffness',
              '--target', 'energy:left@0=1e-6', '--target', 'energy:right@0=2e-6')
    # a problem file whose name is JSON-hostile: still valid JSON everywhere
    hostile = os.path.join(T, 'a"b\\c\nd.yaml')
    with open(P('rotation.yaml')) as src, open(hostile, 'w') as dst:
        dst.write(src.read())
    d = file_json('design', 'design of a file named with a quote, a backslash and a newline', 'design.json', 'design',
                  hostile, '--goal', 'stiffness', '--target', 'energy:left@0=1e-6', '--target', 'energy:right@0=2e-6')
    if d is not None and d['problem'] != hostile:
        fails.append('the hostile file name does not round-trip through design.json: %r' % d['problem'])

# the check can fail: documents that break the schema are refused
bad = [({"structure": "translation", "copies": [5, 2], "tiles": [1.0, 2.0], "total": 3.0, "abserr": 0, "checks": {},
         "method": "x", "schema_version": 1}, 'energy_structure', 'structure tiles as numbers'),
       ({"tiles": [], "total": 0}, 'energy_crease', 'no schema_version'),
       ({"schema_version": 1, "error": {"code": "x", "exit": 7, "message": "", "file": "", "line": 0, "column": 0,
                                        "key": ""}}, 'error', 'exit code 7')]
for doc, kind, what in bad:
    checked += 1
    if not list(kind_validator(kind).iter_errors(doc)) or (kind == 'energy_structure' and whole.is_valid(doc)):
        fails.append('a document with %s passes the schema' % what)

for f in fails:
    print('FAIL:', f)
print('%d documents checked against %s, %d failed' % (checked, os.path.basename(schema_path), len(fails)))
sys.exit(1 if fails else 0)
