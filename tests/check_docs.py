#!/usr/bin/python3
"""Check the relative links of README.md and docs/*.md under ROOT: every target file exists,
every #anchor is a heading of its target (GitHub's slugs), and every doc page is reachable
from README.md.  Also: no reference to the material outside the repository (the folder next to
it that holds the paper and the formulas) in any file of the tree
(sources, tests, problems, docs): the repository stands alone for a user who clones it.
usage: check_docs.py ROOT (exit 0: all good; 1: the problems, listed)"""
import os, re, sys, collections
# spelled in pieces, so that this file does not hold the reference it forbids
OUT = 'sha' + 'red'
FORBIDDEN = re.compile(r'\.\./' + OUT + '|' + OUT + r'/(THEORY|BUILD-NOTES|paper)')
root = sys.argv[1]
pages = ['README.md'] + ['docs/' + f for f in sorted(os.listdir(os.path.join(root, 'docs'))) if f.endswith('.md')]

def strip_code(text):
    text = re.sub(r'^```.*?^```', '', text, flags=re.S | re.M)
    return re.sub(r'`[^`\n]*`', '', text)

def slugs(path):
    out, seen = set(), collections.Counter()
    text = open(path).read()
    text = re.sub(r'^```.*?^```', '', text, flags=re.S | re.M)
    for m in re.finditer(r'^(#{1,6})\s+(.*?)\s*#*\s*$', text, flags=re.M):
        h = m.group(2).lower()
        h = re.sub(r'[^\w\- ]', '', h)      # GitHub keeps letters, digits, _, - and spaces
        h = h.replace(' ', '-')
        s = h if seen[h] == 0 else '%s-%d' % (h, seen[h])
        seen[h] += 1
        out.add(s)
    return out

bad, edges = [], collections.defaultdict(set)
for p in pages:
    full = os.path.join(root, p)
    text = open(full).read()
    for m in FORBIDDEN.finditer(text):
        bad.append('%s: forbidden reference %r' % (p, m.group(0)))
    for m in re.finditer(r'!?\[[^\]]*\]\(([^)\s]+)\)', strip_code(text)):
        t = m.group(1)
        if re.match(r'[a-z]+:', t): continue          # http:, mailto:
        f, _, a = t.partition('#')
        tgt = os.path.normpath(os.path.join(os.path.dirname(p), f)) if f else p
        if not os.path.exists(os.path.join(root, tgt)):
            bad.append('%s: %s -> missing file %s' % (p, t, tgt)); continue
        if tgt.endswith('.md'):
            edges[p].add(tgt)
            if a and a not in slugs(os.path.join(root, tgt)):
                bad.append('%s: %s -> no heading #%s in %s' % (p, t, a, tgt))
seen, todo = {'README.md'}, ['README.md']
while todo:
    for q in edges[todo.pop()]:
        if q not in seen: seen.add(q); todo.append(q)
for p in pages:
    if p not in seen: bad.append('%s: not reachable from README.md' % p)
# the whole tree (not build folders or .git): no reference to material outside the repository
for d, dirs, files in os.walk(root):
    dirs[:] = [x for x in dirs if not (x.startswith('.git') or x.startswith('build') or x == 'out')]
    for f in files:
        full = os.path.join(d, f)
        try:
            text = open(full, encoding='utf-8').read()
        except (UnicodeDecodeError, OSError):
            continue
        rel = os.path.relpath(full, root)
        if rel in pages:
            continue
        for m in FORBIDDEN.finditer(text):
            bad.append('%s: forbidden reference %r' % (rel, m.group(0)))
n = sum(len(v) for v in edges.values())
print('%d pages, %d page-to-page links checked' % (len(pages), n))
for b in bad: print('BAD', b)
sys.exit(1 if bad else 0)
