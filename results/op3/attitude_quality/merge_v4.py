"""Joins the 10-minute support-speed run of the OP3 (model of learning_passes/) from a
run cut after 18 speeds and per-speed runs of the other 42 (speed k with noise seed
1000 + k, as one run gives speed k), into support_10min_v4.csv (speed order) and the
example's table (support_10min_v4.txt).

    python3 merge_v4.py ORDER.csv CUT.csv PER_SPEED_DIR OUT.csv OUT.txt

ORDER.csv: any table of the 60 support speeds in speed order (support_10min_v3.csv);
CUT.csv: the cut run's table; PER_SPEED_DIR/k.csv: speed k's own run, made by
`attitude_quality --robot-type op3 --speeds "VX,VY,VT" --minutes 10 --noise-seed
$((1000 + k)) --threads 1 --csv k.csv`."""
import csv, math, sys
order_csv, cut_csv, per_dir, out_csv, out_txt = sys.argv[1:6]
with open(order_csv) as f:
    r = csv.reader(f); next(r)
    order = [(str(k), ','.join(row[:3])) for k, row in enumerate(r)]
rows = {}
with open(cut_csv) as f:  # the cut run
    r = csv.reader(f); header = next(r)
    for row in r: rows[','.join(row[:3])] = row
for k, s in order:
    try:
        with open(f'{per_dir}/{k}.csv') as f:
            r = csv.reader(f); h = next(r); assert h == header
            row = next(r)
            key = ','.join(row[:3]); assert key == s, (key, s)
            if key in rows:
                assert rows[key] == row, f'speed {k} differs from the cut run'
                print(f'speed {k} ({s}): rerun equals the cut run', file=sys.stderr)
            rows[key] = row
    except FileNotFoundError:
        pass
assert len(rows) == 60, len(rows)
with open(out_csv, 'w', newline='') as f:
    w = csv.writer(f, lineterminator='\n'); w.writerow(header)
    for k, s in order: w.writerow(rows[s])
H = {n: i for i, n in enumerate(header)}
out = ['60 speeds, 20 s settle + 600 s measured each (joined: 18 from one run, 42 one speed each, noise seed 1000 + k)',
       '  v_x    v_y    v_th | fell | FA %   mean τ  max τ | RMS roll pitch ° | mean err roll pitch ° | mean δ: φl   φ̇l    φs    φ̇s  | rms δ: φl  φ̇l   φs   φ̇s | yaw rad/s | acc err r p ° | bias r p °/s | mirr %']
fa = []
for k, s in order:
    v = rows[s]; g = lambda n: float(v[H[n]]) if v[H[n]] != '' else math.nan
    fell = v[H['fell_at_s']] or '-'
    d = math.degrees
    out.append(f"{g('v_x'):+.3f} {g('v_y'):+.3f} {g('v_theta'):+.3f} | {fell:>4} | {g('false_alarm_pct'):5.2f}  {g('mean_tau'):.3f}  {g('max_tau'):.3f} |  {g('rms_roll_deg'):.2f}  {g('rms_pitch_deg'):.2f}      | {g('mean_roll_err_deg'):+.2f} {g('mean_pitch_err_deg'):+.2f}           | {g('mean_delta_roll'):+.2f} {g('mean_delta_roll_rate'):+.2f} {g('mean_delta_pitch'):+.2f} {g('mean_delta_pitch_rate'):+.2f} | {g('rms_delta_roll'):.2f} {g('rms_delta_roll_rate'):.2f} {g('rms_delta_pitch'):.2f} {g('rms_delta_pitch_rate'):.2f} | {g('true_yaw_rate'):+.3f}    | {g('mean_accel_roll_err_deg'):+.2f} {g('mean_accel_pitch_err_deg'):+.2f}   | {d(g('mean_roll_bias')):+.2f} {d(g('mean_pitch_bias')):+.2f}  | {g('mirrored_pct'):5.1f}")
    fa.append((g('false_alarm_pct'), s))
worst = max(fa)
n_over = sum(1 for x, _ in fa if x > 0.5)
n_01 = sum(1 for x, _ in fa if x > 0.1)
fell = sum(1 for k, s in order if rows[s][H['fell_at_s']] != '')
rr = sum(float(rows[s][H['rms_roll_deg']]) for _, s in order) / 60
rp = sum(float(rows[s][H['rms_pitch_deg']]) for _, s in order) / 60
out.append(f"60 speeds, 600 s each: {n_over} with false alarms > 0.5 %, {fell} fell; worst {worst[0]:.2f} % at [{worst[1]}]; above 0.1 %: {n_01}; summed {sum(x for x, _ in fa):.2f} points; mean RMS roll {rr:.2f}°, pitch {rp:.2f}°")
open(out_txt, 'w').write('\n'.join(out) + '\n')
print(out[-1])
