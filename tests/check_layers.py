#!/usr/bin/python3
"""The module graph of libcurvefold, derived from the built objects and the sources, checked
against the layers.

A module is a source file src/LAYER/NAME.c; the layers are the folders, bottom to top, in the
order of CF_LAYERS in CMakeLists.txt (the CLI, src/cli, is above them all).  A module may call
functions and use data of its own layer and of the layers below it, never above, and the calls
between modules must form no cycle (within a layer too: two files that call each other are one
idea cut in two, or a third thing that both should call).  The calls are read from the objects
with nm (defined and undefined global symbols), so a call through a header of the wrong layer is
found whatever the includes say.  The includes are checked too:
- a source file includes only internal headers of its own layer and below (src/L/L.h) and
  public headers (include/curvefold/H.h) of its own layer and below;
- a public header's layer is the layer named in its first line ("Layer: L"), and every function
  it declares is defined in a module of that layer (so the header's claim cannot drift).

usage: check_layers.py SOURCE_DIR BUILD_DIR [--extra LAYER/NAME=OBJECT ...] [--extra-source LAYER/NAME.c=FILE ...]
  --extra adds an object as if it were the module src/LAYER/NAME.c, --extra-source a source file as
  if it were src/LAYER/NAME.c (tests/test_check_layers.sh uses them to show that an upward call, a
  cycle and an upward include fail).  Exit 0: the graph is layered; 1: violations (listed);
  2: usage or a missing object.
"""
import os, re, subprocess, sys


def layers_of(src):
    cm = open(os.path.join(src, 'CMakeLists.txt')).read()
    m = re.search(r'set\(CF_LAYERS ([^)]*)\)', cm)
    if not m:
        sys.exit('check_layers: no set(CF_LAYERS ...) in CMakeLists.txt')
    return m.group(1).split() + ['cli']


def objects(build):
    out = {}
    for top in ('CMakeFiles/curvefold_objects.dir/src', 'CMakeFiles/curvefold_cli.dir/src'):
        root = os.path.join(build, top)
        for d, _, files in os.walk(root):
            for f in files:
                if f.endswith('.c.o'):
                    rel = os.path.relpath(os.path.join(d, f), root)[:-4]  # LAYER/NAME
                    if os.path.exists(os.path.join(SRC, 'src', rel + '.c')):  # else stale: its source moved
                        out[rel] = os.path.join(d, f)
    return out


def symbols(obj):
    r = subprocess.run(['nm', obj], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit('check_layers: nm failed on %s: %s' % (obj, r.stderr.strip()))
    defined, undefined = set(), set()
    for line in r.stdout.splitlines():
        p = line.split()
        if len(p) == 3 and p[1] in 'TDBRCGSV':
            defined.add(p[2])
        elif len(p) == 2 and p[0] == 'U':
            undefined.add(p[1])
    return defined, undefined


def find_cycle(nodes, edges):
    """one cycle (a list of modules) or None"""
    color = {n: 0 for n in nodes}
    stack = []

    def visit(n):
        color[n] = 1
        stack.append(n)
        for m in sorted(edges.get(n, ())):
            if color.get(m) == 1:
                return stack[stack.index(m):] + [m]
            if color.get(m) == 0:
                c = visit(m)
                if c:
                    return c
        stack.pop()
        color[n] = 2
        return None

    for n in sorted(nodes):
        if color[n] == 0:
            c = visit(n)
            if c:
                return c
    return None


def main(argv):
    if len(argv) < 3:
        print(__doc__)
        return 2
    global SRC
    src, build = argv[1], argv[2]
    SRC = src
    extra, extra_src = {}, {}
    i = 3
    while i < len(argv):
        if argv[i] in ('--extra', '--extra-source') and i + 1 < len(argv) and '=' in argv[i + 1]:
            k, v = argv[i + 1].split('=', 1)
            (extra if argv[i] == '--extra' else extra_src)[k] = v
            i += 2
        else:
            print('check_layers: unknown argument %s' % argv[i])
            return 2
    order = layers_of(src)
    rank = {l: k for k, l in enumerate(order)}
    objs = objects(build)
    objs.update(extra)
    if not objs:
        print('check_layers: no objects under %s' % build)
        return 2
    bad = []
    owner, uses = {}, {}
    for mod, obj in sorted(objs.items()):
        layer = mod.split('/')[0]
        if layer not in rank:
            bad.append('%s: not in a layer folder (layers: %s)' % (mod, ' '.join(order)))
            continue
        d, u = symbols(obj)
        uses[mod] = u
        for s in d:
            if s in owner and owner[s] != mod:
                bad.append('%s defined in both %s and %s' % (s, owner[s], mod))
            owner[s] = mod
    edges = {}
    for mod, u in uses.items():
        for s in sorted(u):
            o = owner.get(s)
            if not o or o == mod:
                continue
            edges.setdefault(mod, set()).add(o)
            lm, lo = mod.split('/')[0], o.split('/')[0]
            if rank[lo] > rank[lm]:
                bad.append('upward call: %s (layer %s) uses %s of %s (layer %s)' % (mod, lm, s, o, lo))
    cyc = find_cycle(set(uses), edges)
    if cyc:
        bad.append('cycle: ' + ' -> '.join(cyc))
    # public headers: their layer, and their functions defined in it
    inc = os.path.join(src, 'include', 'curvefold')
    hlayer = {}
    for h in sorted(os.listdir(inc)):
        if not h.endswith('.h'):
            continue
        text = open(os.path.join(inc, h)).read()
        m = re.search(r'Layer: (\w+)', text.split('\n', 1)[0])
        if not m or m.group(1) not in rank:
            bad.append('include/curvefold/%s: the first line names no layer ("Layer: L")' % h)
            continue
        hlayer['curvefold/' + h] = m.group(1)
        for f in re.findall(r'^[A-Za-z][\w \*]*?\b(cf_\w+)\s*\(', text, re.M):
            o = owner.get(f)
            if o is None:
                bad.append('include/curvefold/%s declares %s, which no module defines' % (h, f))
            elif o.split('/')[0] != m.group(1):
                bad.append('include/curvefold/%s (layer %s) declares %s, defined in %s' % (h, m.group(1), f, o))
    # includes of the sources
    sources = []
    for d, _, files in os.walk(os.path.join(src, 'src')):
        for f in sorted(files):
            if f.endswith('.c') or f.endswith('.h'):
                sources.append((os.path.join(d, f), os.path.relpath(os.path.join(d, f), os.path.join(src, 'src'))))
    for rel, path in sorted(extra_src.items()):
        sources.append((path, rel))
    for path, rel in sources:
        d = os.path.dirname(os.path.join(src, 'src', rel))
        layer = rel.split('/')[0]
        if layer not in rank:
            bad.append('src/%s: not in a layer folder' % rel)
            continue
        for n, line in enumerate(open(path), 1):
            m = re.match(r'\s*#\s*include\s+"([^"]+)"', line)
            if not m:
                continue
            h = m.group(1)
            if h in hlayer:
                hl = hlayer[h]
            elif '/' in h and h.split('/')[0] in rank:
                hl = h.split('/')[0]
            elif os.path.exists(os.path.join(d, h)):
                hl = layer
            elif h == 'curvefold.h':
                hl = 'cli'  # the umbrella: every layer, for users and the CLI
            else:
                bad.append('src/%s:%d: includes "%s", which is no header of a layer' % (rel, n, h))
                continue
            if rank[hl] > rank[layer]:
                bad.append('src/%s:%d: upward include of "%s" (layer %s) from layer %s' % (rel, n, h, hl, layer))
    nmods = len(uses)
    nedges = sum(len(v) for v in edges.values())
    if bad:
        for b in bad:
            print('check_layers: ' + b)
        print('check_layers: %d violations in %d modules' % (len(bad), nmods))
        return 1
    print('check_layers: %d modules in %d layers, %d calls between modules, no upward call or include, no cycle'
          % (nmods, len(order), nedges))
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
