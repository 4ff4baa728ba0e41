"""Format grid_out.txt as the markdown table of docs/glued_plectoneme_derivation.md §6."""
import re
rows = []
for line in open('grid_out.txt'):
    if not re.match(r'^(balance|variational)', line): continue
    meth = line.split()[0]
    d = dict(re.findall(r'(\w+)=([-+0-9.e]+)', line))
    rows.append((meth, d))
print('| method | F [pN] | L [nm] | ΔLk | b | M3 [pN nm] | r [nm] | α [rad] | m | 2L2 [nm] | L1 [nm] | s1 [nm] | ln(z3−1) | ext [nm] | G [pN nm] | max res |')
print('|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|')
for meth, d in rows:
    print('| ' + ' | '.join([meth, d['F'], d['L'], d['dLk'], d['b'], d['M3'], d['r'], d['alpha'], d['m'], d['twoL2'] if 'twoL2' in d else d['2L2'],
                             d['L1'], d['s1'], d['ln_eps'], d['ext'], d['G'], d['maxres']]) + ' |')
