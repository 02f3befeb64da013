#!/usr/bin/python3
"""scan.nc opened by the clients its users open it in, against scan.csv of the same scan.

usage: check_netcdf.py DIR...   (each DIR holds scan.nc and scan.csv of one scan)

For each scan:
- xarray (python3-xarray on the netCDF4 backend) opens scan.nc; its dimensions are the axis keys,
  last axis first (the first axis varies fastest, as in scan.csv); every value of every variable
  equals scan.csv's bit for bit (a CSV cell is %.17g, which reads back to the same double; an
  empty cell is a value that is not finite: NaN where no fold, inf where a margin is undefined);
  status decodes through flag_values/flag_meanings to scan.csv's status names; the coordinates are
  scan.csv's axis values; the attributes name the problem, the overrides and t as scan.json does;
- VTK's NetCDF CF reader (vtkNetCDFCFReader, the reader ParaView uses for .nc) reads it as an
  image of the grid with the same E_total.
Exit 0 when every check passes; the failures are listed.
"""
import csv, json, math, os, struct, sys

import numpy as np
import xarray as xr

fails = []
checks = 0


def check(cond, what):
    global checks
    checks += 1
    if not cond:
        fails.append(what)


def bits(v):
    return struct.pack('<d', v)


def same(csv_cell, value):
    """a CSV cell (text) and a double: the same number, or both not finite"""
    if csv_cell == '':
        return not math.isfinite(value)
    return math.isfinite(value) and bits(float(csv_cell)) == bits(float(value))


COLUMNS = ['E_left', 'E_right', 'E_total', 'abserr', 'margin_rulings_left', 'margin_rulings_right', 'margin_kappa',
           'fail_s']


def check_scan(d):
    rows = list(csv.reader(open(os.path.join(d, 'scan.csv'))))
    head, rows = rows[0], rows[1:]
    meta = json.load(open(os.path.join(d, 'scan.json')))
    keys = [a['key'] for a in meta['axes']]
    check(head[:len(keys)] == keys, '%s: scan.csv begins with the axis keys' % d)
    ds = xr.open_dataset(os.path.join(d, 'scan.nc'))
    check(list(ds['E_total'].dims) == keys[::-1], '%s: the dimensions are the axis keys, last first: %s' %
          (d, ds['E_total'].dims))
    shape = tuple(a['n'] for a in meta['axes'])[::-1]
    check(ds['E_total'].shape == shape, '%s: E_total has the grid shape %s: %s' % (d, shape, ds['E_total'].shape))
    n = len(rows)
    check(n == meta['points'], '%s: scan.csv has every point' % d)
    for c in COLUMNS:
        v = ds[c].values.reshape(-1)  # C order: the first axis fastest, as the CSV's rows
        col = head.index(c)
        bad = [i for i in range(n) if not same(rows[i][col], v[i])]
        check(not bad, '%s: %s equals scan.csv bit for bit (first differing row %s: csv %r, nc %r)' %
              (d, c, bad[0] + 2 if bad else '-', rows[bad[0]][col] if bad else '', v[bad[0]] if bad else ''))
    st = ds['status']
    names = dict(zip([int(x) for x in st.attrs['flag_values']], st.attrs['flag_meanings'].split()))
    sv = st.values.reshape(-1)
    col = head.index('status')
    bad = [i for i in range(n) if names.get(int(sv[i])) != rows[i][col]]
    check(not bad, '%s: status decodes through flag_values/flag_meanings to scan.csv\'s names (row %s)' %
          (d, bad[0] + 2 if bad else '-'))
    check(st.dtype == np.int8, '%s: status is a byte variable' % d)
    # the coordinates are the CSV's axis values: point i's index along axis k
    for k, key in enumerate(keys):
        cv = ds[key].values
        stride = int(np.prod([a['n'] for a in meta['axes'][:k]]))
        bad = [i for i in range(n) if not same(rows[i][k], cv[(i // stride) % len(cv)])]
        check(not bad, '%s: the coordinate %s holds scan.csv\'s axis values' % (d, key))
    check(ds.attrs.get('problem') == meta['problem'], '%s: the problem attribute is scan.json\'s' % d)
    ov = ds.attrs.get('overrides', '')
    check((ov.split('\n') if ov else []) == meta['overrides'], '%s: the overrides are scan.json\'s: %r' % (d, ov))
    check(bits(float(ds.attrs['t'])) == bits(float(meta['t'])), '%s: t is scan.json\'s' % d)
    check(ds.attrs.get('curvefold_version') == meta['curvefold'], '%s: the version is recorded' % d)
    check(ds['E_total'].attrs.get('units') == 'modulus * length^3', '%s: the energies have units' % d)
    for key in keys:
        if key.split('.')[-1] in ('kappa', 'tau', 'kappa0'):
            check(ds[key].attrs.get('units') == '1/length', '%s: %s has units 1/length' % (d, key))
        if key == 't':
            check(ds[key].attrs.get('units') == '1', '%s: t is dimensionless' % d)
    ds.close()
    check_vtk(d, keys, rows, head)


def check_vtk(d, keys, rows, head):
    try:
        import vtk
    except ImportError:
        fails.append('%s: VTK (python3-vtk9) is not installed' % d)
        return
    r = vtk.vtkNetCDFCFReader()
    r.SetFileName(os.path.join(d, 'scan.nc'))
    r.UpdateMetaData()
    for i in range(r.GetNumberOfVariableArrays()):
        r.SetVariableArrayStatus(r.GetVariableArrayName(i), 1)
    r.SetDimensions('(' + ', '.join(keys[::-1]) + ')')
    r.Update()
    o = r.GetOutput()
    check(o is not None and o.GetNumberOfPoints() == len(rows),
          '%s: VTK reads the grid of %d points (%s)' % (d, len(rows), o.GetNumberOfPoints() if o else None))
    a = o.GetPointData().GetArray('E_total') if o else None
    check(a is not None, '%s: VTK finds E_total' % d)
    if a is None:
        return
    col = head.index('E_total')
    bad = [i for i in range(len(rows)) if not same(rows[i][col], a.GetValue(i))]
    check(not bad, '%s: VTK\'s E_total is scan.csv\'s, point by point (row %s)' % (d, bad[0] + 2 if bad else '-'))


for d in sys.argv[1:]:
    check_scan(d)
for f in fails:
    print('FAIL:', f)
print('%d checks, %d failed' % (checks, len(fails)))
sys.exit(1 if fails else 0)
