# tests/data/text/make_fixtures.py: writes the DAQ-dialect fixtures of this folder (run once;
# the files are committed). Every file holds the same 12 rows at 1000 Hz:
#   t = i / 1000 s, a1 = round(sin(0.7 i), 6), a2 = (i % 4) * 0.25 - 0.5   (i = 0..11)
# in the layout one exporter writes (see PROVENANCE.md). tests/test_ingest.c computes the
# same values from the formula and compares.
import math

rows = [(i / 1000, round(math.sin(0.7 * i), 6), (i % 4) * 0.25 - 0.5) for i in range(12)]

def dec(x, comma):
    s = '%.6f' % x
    return s.replace('.', ',') if comma else s

def write(name, text, newline='\n', bom=False):
    data = text.replace('\n', newline).encode('utf-8')
    with open(name, 'wb') as f:
        f.write((b'\xef\xbb\xbf' if bom else b'') + data)

# Dewesoft-style: BOM, semicolons, decimal comma, a unit row, CRLF.
write('dewesoft.csv', 'Time;AI 1;AI 2\n[s];[g];[g]\n' +
      ''.join('%s;%s;%s\n' % (dec(t, 1), dec(a, 1), dec(b, 1)) for t, a, b in rows),
      newline='\r\n', bom=True)
# NI LabVIEW "Write to Spreadsheet" style: tab-separated, X_Value.
write('ni_xvalue.txt', 'X_Value\tAI0\tAI1\n' +
      ''.join('%s\t%s\t%s\n' % (dec(t, 0), dec(a, 0), dec(b, 0)) for t, a, b in rows))
# catman-style ASCII: space-separated with bracketed units in the header.
write('spaces_units.txt', 't [s]  a1 [g]  a2 [g]\n' +
      ''.join('%s  %s  %s\n' % (dec(t, 0), dec(a, 0), dec(b, 0)) for t, a, b in rows))
# A trailing separator on every line (header too), time after an underscore.
write('trailing.csv', 't_s,a1,a2,\n' +
      ''.join('%s,%s,%s,\n' % (dec(t, 0), dec(a, 0), dec(b, 0)) for t, a, b in rows))
# Quoted fields with decimal commas inside the quotes, comma-separated.
write('quoted.csv', '"Relative Time","a1","a2"\n' +
      ''.join('"%s","%s","%s"\n' % (dec(t, 1), dec(a, 1), dec(b, 1)) for t, a, b in rows))
# German export: Zeit [s], units in brackets, m/s² in UTF-8, decimal comma.
write('german.csv', 'Zeit [s];Beschl. 1 [m/s\u00b2];Beschl. 2 [m/s\u00b2]\n' +
      ''.join('%s;%s;%s\n' % (dec(t, 1), dec(a, 1), dec(b, 1)) for t, a, b in rows))
# French: Temps (s), time in milliseconds in Spanish: Tiempo [ms].
write('french.csv', 'Temps (s);a1 (g);a2 (g)\n' +
      ''.join('%s;%s;%s\n' % (dec(t, 1), dec(a, 1), dec(b, 1)) for t, a, b in rows))
write('spanish_ms.csv', 'Tiempo [ms],a1,a2\n' +
      ''.join('%s,%s,%s\n' % ('%.3f' % (t * 1000), dec(a, 0), dec(b, 0)) for t, a, b in rows))
# No header at all, the time unnamed in column 1: refused as a time ramp unless named.
write('unnamed_time.csv', ''.join('%s,%s,%s\n' % (dec(t, 0), dec(a, 0), dec(b, 0))
                                  for t, a, b in rows + [(i / 1000, round(math.sin(0.7 * i), 6),
                                                          (i % 4) * 0.25 - 0.5)
                                                         for i in range(12, 20)]))
# NI LVM (LabVIEW's Write To Measurement File): file header and segment header, each closed
# by ***End_of_Header***, tab-separated; one X column and a trailing Comment column.
lvm_head = ('LabVIEW Measurement\t\nWriter_Version\t2\nReader_Version\t2\nSeparator\tTab\n'
            'Decimal_Separator\t%s\nMultiple_Headers\tNo\nX_Columns\t%s\nTime_Pref\tRelative\n'
            'Operator\tgearrig\nDate\t2026/12/19\nTime\t10:00:00.000\n***End_of_Header***\t\n\n'
            'Channels\t2\t\nSamples\t12\t12\t\nDate\t2026/12/19\t2026/12/19\t\n'
            'Time\t10:00:00.000\t10:00:00.000\t\nY_Unit_Label\tg\tg\t\n'
            'X_Dimension\tTime\tTime\t\nX0\t0.0000000000000000E+0\t0.0000000000000000E+0\t\n'
            'Delta_X\t%s\t%s\t\n***End_of_Header***\t\n')
write('labview.lvm', lvm_head % ('.', 'One', '1.000000E-3', '1.000000E-3') +
      'X_Value\tAI0\tAI1\tComment\n' +
      ''.join('%s\t%s\t%s\t\n' % (dec(t, 0), dec(a, 0), dec(b, 0)) for t, a, b in rows))
write('labview_no_x.lvm', lvm_head % (',', 'No', '1,000000E-3', '1,000000E-3') +
      'AI0\tAI1\tComment\n' +
      ''.join('%s\t%s\t\n' % (dec(a, 1), dec(b, 1)) for t, a, b in rows))
