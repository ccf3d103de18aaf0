# Random mooring systems for tests/cli/system_soak.sh: a platform held in heave, roll and pitch
# on 3 to 8 legs (some with a seabed, some with bending stiffness), sometimes a free buoy on the
# first leg, a random horizontal load and yaw moment. `python3 system_gen.py SEED` prints one.
import random, math, sys
seed = int(sys.argv[1]); random.seed(seed)
n = random.randint(3, 8)
depth = random.choice([50, 100, 200, 500])
R = depth * random.uniform(2.5, 6)
rf = random.uniform(5, 30)
out = ["title: soak %d" % seed, "points:"]
for i in range(n):
    t = 2*math.pi*i/n + random.uniform(-0.2, 0.2)
    out.append("  a%d: {position: [%.6g, %.6g, %.6g], fixed: xyz}" % (i, R*math.cos(t), R*math.sin(t), -depth))
buoy = random.random() < 0.3
if buoy:
    out.append("  buoy: {position: [%.6g, 0, %.6g], mass: %.6g, volume: %.6g}" % (R*0.5, -depth*0.5, random.uniform(500, 5000), random.uniform(5, 30)))
F = random.uniform(0, 2e6) * (depth/200)
out += ["bodies:", "  platform:", "    position: [0, 0, 0, 0, 0, 0]", "    fixed: [z, roll, pitch]",
        "    force: [%.6g, %.6g, 0, 0, 0, %.6g]" % (F*random.uniform(-1,1), F*random.uniform(-1,1), F*random.uniform(-5,5)),
        "lines:"]
w = random.choice([100, 400, 1300]); EA = random.choice([1e8, 7.5e8]); EI = random.choice([0, 0, 1e3])
for i in range(n):
    chord = math.hypot(R - rf, depth - 10)
    Lmax = 0.97 * ((R - rf) + (depth - 10))
    L = random.uniform(1.01 * chord, max(1.02 * chord, Lmax))
    t = 2*math.pi*i/n
    seab = random.random() < 0.8
    if buoy and i == 0:
        out += ["  - name: l%da" % i, "    rod: {segments: [{length: %.6g, EA: %.6g, EI: %g, weight: %g}]}" % (L*0.6, EA, EI, w),
                "    ends: {start: {point: a0}, end: {point: buoy}}"]
        if seab: out.append("    seabed: {z: %g, stiffness: 1e5}" % -depth)
        out += ["  - name: l%db" % i, "    rod: {segments: [{length: %.6g, EA: %.6g, EI: %g, weight: %g}]}" % (L*0.6, EA, EI, w*0.3),
                "    ends: {start: {point: buoy}, end: {body: platform, offset: [%.6g, %.6g, -10]}}" % (rf*math.cos(t), rf*math.sin(t))]
        continue
    out += ["  - name: l%d" % i, "    rod: {segments: [{length: %.6g, EA: %.6g, EI: %g, weight: %g}]}" % (L, EA, EI, w),
            "    ends: {start: {point: a%d}, end: {body: platform, offset: [%.6g, %.6g, -10]}}" % (i, rf*math.cos(t), rf*math.sin(t))]
    if seab: out.append("    seabed: {z: %g, stiffness: 1e5}" % -depth)
out.append("discretization: {nodes: 31}")
print("\n".join(out))
