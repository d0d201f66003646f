"""The neck muscles of the head-neck cases, shared by scripts/make_headneck_case.py (the
synthetic neck) and scripts/make_headneck_anatomical_case.py (the BodyParts3D neck). A Neck says
where the case's joints and bodies are: joint[body] = (x, z) of the joint below the body [mm,
world at the neutral pose, x forward, z up], origin[body] = (x, y, z) of the body frame's origin
[mm] (body axes parallel to the world's at the neutral pose)."""
import math


class Neck:
    def __init__(self, joint, origin):
        self.joint, self.origin = joint, origin
        # one scale: the OpenSim neck's T1-C7 to C0-C1 distance onto ours
        self.osim_scale = (math.hypot(joint['head'][0] - joint['T1'][0], joint['head'][1] - joint['T1'][1]) /
                           (1e3 * math.hypot(OSIM_JOINT['skull'][0] - OSIM_J7[0], OSIM_JOINT['skull'][1] - OSIM_J7[1])))

    def local(self, body, p):
        """A world point [mm] in body's frame at the neutral pose."""
        o = self.origin[body]
        return (p[0] - o[0], p[1] - o[1], p[2] - o[2])


# The neck muscles with data at hand (issue 7's optional part): of seed 002's list only the
# trapezius is in seed 004 Table C (Yamaguchi et al. 1990); the levator scapulae, also there, is
# added. Attachments assumed from typical adult anatomy (world, mm, T1 at the origin, x forward,
# y left): upper trapezius from the superior nuchal line (-60, +-25, 150) to the lateral clavicle
# (10, +-130, 0), levator scapulae from C1's transverse process (5, +-40, 127) to the scapula's
# superior angle (-70, +-70, -20); the shoulder girdle moves with T1. Resting length = the
# neutral path length (seed 003's convention), F_max = Table C's phi0, the parallel element on
# F_max / 35 N/cm^2; excited as the other neck muscles (MUSCLE_EXCITATION below).
# The synthetic neck's joints below T1's, C1's and the head's attachments, in whose world the
# attachments above were assumed: a point p on body b is placed at p - SYNTHETIC_JOINT[b] + the
# case's joint below b.
SYNTHETIC_JOINT = {'T1': (0, 10), 'C1': (7, 118), 'head': (6, 135)}
NECK_MUSCLES = [('upper_trapezius', 'T1', (10, 130, 0), 'head', (-60, 25, 150), 204.29),
                ('levator_scapulae', 'T1', (-70, 70, -20), 'C1', (5, 40, 127), 80.64)]


# What the activation keys say about the tone before the pulse: the synthetic neck has no
# gravity to balance; the anatomical case solves its tone (initial_equilibrium.tone).
NO_TONE = 'no tone before the pulse (no gravity to balance it)'
TONE_SOLVED = 'the tone before the pulse: initial_equilibrium.tone'


def activation_lines(excitation, tone=NO_TONE):
    """The neck muscles' activation keys."""
    return ['    min_activation: 0           # %s' % tone,
            '    initial_activation: 0',
            '    excitation: %s' % excitation]


def passive_line(fmax, passive):
    """The muscle's parallel element: seed 003's on F_max / 35 N/cm^2 (passive None: the
    synthetic neck's, with which it was tuned), or Thelen 2003's at the strain `passive`."""
    if passive is None:
        return '    pe_area: %.6g m^2' % (fmax / 35e4)
    return '    passive_strain: %g             # Thelen 2003\'s parallel element: F_max at this strain' % passive


def neck_muscles(neck, excitation, tone=NO_TONE, passive=None):
    out = []
    for name, b1, p1, b2, p2, fmax in NECK_MUSCLES:
        for side, sy in (('l', 1), ('r', -1)):
            out.append('  - name: %s_%s' % (name, side))
            out.append('    type: muscle                    # seed 004 Table C: phi0 = %g N' % fmax)
            out.append('    path:')
            for body, p in ((b1, p1), (b2, p2)):
                (jx, jz), (sx, sz) = neck.joint[body], SYNTHETIC_JOINT[body]
                q = neck.local(body, (p[0] - sx + jx, sy * p[1], p[2] - sz + jz))
                out.append('      - {body: %s, point: [%g mm, %g mm, %g mm]}' % ((body,) + tuple(round(c, 4) for c in q)))
            out.append('    max_force: %g N' % fmax)
            out.append('    optimal_length: initial')
            out.append('    tendon_slack: 0 m')
            out.append(passive_line(fmax, passive))
            out.extend(activation_lines(excitation, tone))
    return out


# --- The neck muscles of seed 002's list (issue 7): semispinalis capitis and cervicis, splenius
# capitis and cervicis, sternocleidomastoid, longus colli (+ scalenus anterior), from the OpenSim
# head-neck model of Mortensen, Vasavada & Merryweather (2018, "The inclusion of hyoid muscles
# improve moment generating capacity and dynamic simulations in musculoskeletal models of the
# head and neck", PLOS ONE; its muscle morphometry after Vasavada, Li & Delp 1998, Spine
# 23(4):412-422):
# maximum isometric force, optimal fibre and tendon slack lengths and the attachment points,
# right side (the left mirrored), in the model's body frames (x forward, y up, z right) [m] —
# numbers as published with that model, read from its .osim file.
# The model's neutral-pose joint chain (offset of each intervertebral joint in the lower and the
# upper body frame, all frames parallel at the neutral pose): body origins follow, in its
# "spine" frame (= ribcage frame; clavicle frame: at (-0.010516, 0.298824, 0.019607), turned
# 0.139626 rad about y).
OSIM_J7 = (-0.042333, 0.321996)   # T1-C7 joint in the spine frame
OSIM_CHAIN = [('cerv7', (0.007471, -0.006177)),                     # (body, offset in it of its lower joint)
              ('cerv6', (0.014479, 0.013522), (0.010288, -0.004440)),  # (body, upper joint in the
              ('cerv5', (0.010759, 0.010650), (0.006193, -0.008902)),  #  body below, lower joint in it)
              ('cerv4', (0.009208, 0.008137), (0.005483, -0.012801)),
              ('cerv3', (0.007995, 0.006969), (0.005145, -0.009852)),
              ('cerv2', (0.005734, 0.005527), (0.005931, -0.012266)),
              ('cerv1', (0.007526, 0.023244), (0.046367, 0.003845)),
              ('skull', (0.047350, 0.016297), (0.0, 0.0))]
OSIM_BODY = {'spine': 'T1', 'ribcage': 'T1', 'clavicle': 'T1', 'cerv7': 'C7', 'cerv6': 'C6',
             'cerv5': 'C5', 'cerv4': 'C4', 'cerv3': 'C3', 'cerv2': 'C2', 'cerv1': 'C1', 'skull': 'head'}
# (name, F_max [N], l_opt [m], l_ts [m], [(osim body, point [m])...]) — right side
OSIM_MUSCLES = [
    ('semispinalis_capitis_thx', 89.67, 0.07367, 0.07464,
     [('spine', (-0.076101, 0.336273, 0.030925)), ('skull', (-0.072625, 0.018935, 0.010509))]),
    ('semispinalis_capitis_c5', 89.67, 0.06955, 0.04762,
     [('cerv5', (-0.010169, 0.012605, 0.025668)), ('skull', (-0.070448, 0.018935, 0.017041))]),
    ('semispinalis_cervicis', 89.67, 0.07118, 0.02865,
     [('spine', (-0.079282, 0.311899, 0.023234)), ('cerv3', (-0.044390, -0.003517, 0.002621))]),
    ('splenius_capitis_thx', 69.314, 0.09879, 0.08512,
     [('spine', (-0.092544, 0.302140, 0.002674)), ('skull', (-0.038021, 0.010414, 0.051342))]),
    ('splenius_capitis_c6', 69.314, 0.10029, 0.02746,
     [('cerv6', (-0.053084, 0.017990, 0.003331)), ('skull', (-0.058358, 0.018159, 0.041657))]),
    ('splenius_cervicis', 69.314, 0.09225, 0.10529,
     [('spine', (-0.114503, 0.233694, 0.003654)), ('cerv3', (-0.008596, 0.010977, 0.025832))]),
    ('sternocleidomastoid_sternal', 186.165, 0.11095, 0.05766,
     [('ribcage', (-0.000624, 0.291338, 0.008556)), ('skull', (-0.004828, 0.006561, 0.060876))]),
    ('sternocleidomastoid_cleidomastoid', 93.0825, 0.11320, 0.03689,
     [('clavicle', (0.003458, 0.004830, 0.031371)), ('skull', (-0.004828, 0.006561, 0.060876))]),
    ('sternocleidomastoid_cleido_occipital', 93.0825, 0.11097, 0.07138,
     [('clavicle', (0.003458, 0.004830, 0.031371)), ('skull', (-0.033136, 0.021775, 0.062864))]),
    ('longus_colli_c1thx', 32.319, 0.09163, 0.08998,
     [('spine', (-0.043563, 0.270341, 0.003297)), ('cerv7', (0.025341, 0.001201, 0.004369)),
      ('cerv6', (0.025275, 0.002523, 0.004391)), ('cerv5', (0.024336, 0.002490, 0.004260)),
      ('cerv4', (0.024085, 0.003615, 0.004140)), ('cerv3', (0.024161, 0.006586, 0.004020)),
      ('cerv2', (0.023178, 0.010628, 0.003888)), ('cerv1', (0.063625, 0.005265, 0.003386))]),
    ('scalenus_anterior', 138.915, 0.04218, 0.05366,
     [('ribcage', (-0.019063, 0.296293, 0.047145)), ('cerv4', (0.007788, 0.008629, 0.025373))])]


# --- The rest of that model's cervical muscles (session 37): the cervical erector spinae
# (longissimus capitis and cervicis, iliocostalis cervicis), the suboccipitals (rectus capitis
# posterior major and minor, obliquus capitis superior and inferior), longus capitis, longus colli's
# two lower parts and scalenus medius and posterior. Of the model's neck muscles only these were
# missing; its trapezius and levator scapulae are left out (the case has seed 004's, above), and
# its hyoid muscles (they need a hyoid body). Numbers as in the model's scaled distribution
# ("HYOID_Scaled", credits J. Mortensen, Mortensen et al. 2018; the copy read is
# osim_files/HYOID_HeadNeckNeural_Model_Detailed.osim of github.com/utkuoguzman/
# HeadNeck_Control_w_Sensors_Opensim4_6), whose bodies are the ones above each scaled uniformly
# (OpenSim's scale tool): every point and joint offset of a body is OSIM_MUSCLES's times one factor
# per body, and l_opt, l_ts follow the path length. SCALED_ANCHOR gives each factor from a number
# both copies hold; tests/python/test_headneck_muscles.py maps the muscles both hold back onto
# OSIM_MUSCLES (points to 3 um, lengths to 0.1 %).
SCALED_ANCHOR = {  # body: (its number in the scaled copy, the same in the tables above)
    'spine': (-0.0475, OSIM_J7[0]),       # the T1-C7 joint's x in the spine frame
    'cerv': (0.00684, OSIM_CHAIN[0][1][0]),  # C7's lower joint offset, x (all seven vertebrae alike)
    'skull': (-0.06164, -0.058358)}      # splenius capitis's skull point, x
# (name, F_max [N], l_opt [m], l_ts [m], [(osim body, point [m])...]) -- right side, scaled copy
OSIM_MORE_SCALED = [
    ('longissimus_capitis', 43.652, 0.07185, 0.023946,
     [('cerv6', (-0.00817, 0.01515, 0.02759)), ('skull', (-0.0344, 0.0051, 0.055))]),
    ('longissimus_cervicis', 28.07, 0.131813, 0.042329,
     [('spine', (-0.10994, 0.27586, 0.03215)), ('spine', (-0.10918, 0.30238, 0.03041)),
      ('spine', (-0.09978, 0.32692, 0.02919)), ('spine', (-0.0813, 0.373, 0.0279)),
      ('cerv4', (-0.00709, 0.01157, 0.0261))]),
    ('iliocostalis_cervicis', 28.07, 0.080895, 0.025706,
     [('spine', (-0.10349, 0.32797, 0.0533)), ('spine', (-0.08374, 0.37638, 0.04035)),
      ('cerv5', (-0.0094, 0.01258, 0.026))]),
    ('rectus_capitis_posterior_major', 45.668, 0.037, 0.022832,
     [('cerv2', (-0.03637, -0.00647, 0.0024)), ('skull', (-0.0604, 0.009, 0.023))]),
    ('rectus_capitis_posterior_minor', 25.088, 0.019, 0.016897,
     [('cerv1', (0.00007, 0.0009, 0.0061)), ('skull', (-0.0667, 0.009, 0.0145))]),
    ('obliquus_capitis_superior', 51.107, 0.025, 0.020417,
     [('cerv1', (0.03505, 0.00385, 0.042)), ('skull', (-0.04758, 0.00931, 0.03818))]),
    ('obliquus_capitis_inferior', 63.406, 0.038, 0.015607,
     [('cerv2', (-0.03637, -0.00647, 0.00547)), ('cerv1', (0.02996, 0.00349, 0.03791))]),
    ('longus_capitis', 89.964, 0.038, 0.041297,
     [('cerv4', (0.00652, 0.01164, 0.0242)), ('cerv3', (0.01197, 0.01009, 0.01897)),
      ('cerv2', (0.0172, 0.00829, 0.01477)), ('cerv1', (0.05818, 0.00309, 0.01159)),
      ('skull', (0.0098, 0.01596, 0.0036))]),
    ('longus_colli_c1c5', 32.319, 0.03592, 0.035239,
     [('cerv5', (0.00669, 0.00889, 0.0238)), ('cerv4', (0.01121, 0.00749, 0.0207)),
      ('cerv2', (0.01739, 0.00159, 0.01365)), ('cerv1', (0.05725, 0.00482, 0.0062))]),
    ('longus_colli_c5thx', 32.319, 0.05758, 0.054794,
     [('spine', (-0.04981, 0.30296, 0.0068)), ('spine', (-0.04825, 0.32027, 0.01022)),
      ('spine', (-0.04566, 0.33463, 0.01337)), ('spine', (-0.04466, 0.3436, 0.01508)),
      ('spine', (-0.04239, 0.35783, 0.01778)), ('cerv7', (0.01111, 0.00731, 0.01979)),
      ('cerv6', (0.00961, 0.00713, 0.02216)), ('cerv5', (0.00669, 0.00889, 0.0238))]),
    ('scalenus_medius', 100.94, 0.05, 0.061508,
     [('ribcage', (-0.03398, 0.34333, 0.0627)), ('cerv3', (-0.00902, 0.00981, 0.02119))]),
    ('scalenus_posterior', 76.93, 0.062, 0.072845,
     [('ribcage', (-0.03638, 0.3127, 0.1062)), ('cerv5', (-0.0032, 0.01371, 0.0257))])]
# the muscles both copies hold, as the scaled copy has them (tests/python/test_headneck_muscles.py)
OSIM_SHARED_SCALED = [
    ('scalenus_anterior', 138.915, 0.042, 0.053421,
     [('ribcage', (-0.02139, 0.33246, 0.0529)), ('cerv4', (0.00713, 0.0079, 0.02323))]),
    ('splenius_capitis_c6', 69.314, 0.095, 0.026013,
     [('cerv6', (-0.0486, 0.01647, 0.00305)), ('skull', (-0.06164, 0.01918, 0.044))]),
    ('semispinalis_capitis_thx', 89.67, 0.068, 0.06889,
     [('spine', (-0.08539, 0.37732, 0.0347)), ('skull', (-0.07671, 0.02, 0.0111))]),
    ('longus_colli_c1thx', 32.319, 0.08913, 0.087519,
     [('spine', (-0.04888, 0.30334, 0.0037)), ('cerv7', (0.0232, 0.0011, 0.004)),
      ('cerv6', (0.02314, 0.00231, 0.00402)), ('cerv5', (0.02228, 0.00228, 0.0039)),
      ('cerv4', (0.02205, 0.00331, 0.00379)), ('cerv3', (0.02212, 0.00603, 0.00368)),
      ('cerv2', (0.02122, 0.00973, 0.00356)), ('cerv1', (0.05825, 0.00482, 0.0031))])]


# OSIM_MORE_SCALED in groups, for make_headneck_anatomical_case.py --more-muscles GROUP,...
MORE_GROUPS = {
    'erector': ('longissimus_capitis', 'longissimus_cervicis', 'iliocostalis_cervicis'),
    'suboccipital': ('rectus_capitis_posterior_major', 'rectus_capitis_posterior_minor',
                     'obliquus_capitis_superior', 'obliquus_capitis_inferior'),
    'longus_capitis': ('longus_capitis',),
    'longus_colli': ('longus_colli_c1c5', 'longus_colli_c5thx'),
    'scalenus': ('scalenus_medius', 'scalenus_posterior')}


def more_muscles(groups):
    """OSIM_MORE_SCALED's muscles of the named groups ('all': every one), in OSIM_MUSCLES's
    frames."""
    names = set(sum(MORE_GROUPS.values(), ())) if 'all' in groups else \
        set(sum((MORE_GROUPS[g] for g in groups), ()))
    return unscaled([m for m in OSIM_MORE_SCALED if m[0] in names])


def scale_factor(body):
    """The scaled copy's lengths on `body` over the tables' (one per body)."""
    key = 'spine' if body in ('spine', 'ribcage') else 'skull' if body == 'skull' else 'cerv'
    scaled, ours = SCALED_ANCHOR[key]
    return scaled / ours


def unscaled(muscles):
    """Muscles of the scaled copy in OSIM_MUSCLES's frames: points divided by their body's factor,
    l_opt and l_ts by the path's length ratio (OpenSim scales them with the path)."""
    out = []
    scaled_origin = osim_frames(scale_factor)[0]
    for name, fmax, lopt, lts, pts in muscles:
        ours = [(b, tuple(c / scale_factor(b) for c in p)) for b, p in pts]
        scaled_pts = [osim_point(b, p, scaled_origin) for b, p in pts]
        k = path_length([osim_point(b, p) for b, p in ours]) / path_length(scaled_pts)
        out.append((name, fmax, lopt * k, lts * k, ours))
    return out


def osim_frames(factor=lambda body: 1.0):
    """Origins and lower-joint centres of the OpenSim bodies in its spine frame, neutral pose;
    with `factor`, of a copy whose every body's offsets are the tables' times factor(body)."""
    j7 = tuple(c * factor('spine') for c in OSIM_J7)
    origin = {'spine': (0.0, 0.0), 'ribcage': (0.0, 0.0)}
    joint = {'spine': j7, 'ribcage': j7, 'clavicle': j7}
    body, off = OSIM_CHAIN[0]
    joint[body] = j7
    origin[body] = (j7[0] - off[0] * factor(body), j7[1] - off[1] * factor(body))
    below = body
    for body, up, low in OSIM_CHAIN[1:]:
        j = (origin[below][0] + up[0] * factor(below), origin[below][1] + up[1] * factor(below))
        joint[body] = j
        origin[body] = (j[0] - low[0] * factor(body), j[1] - low[1] * factor(body))
        below = body
    return origin, joint


OSIM_ORIGIN, OSIM_JOINT = osim_frames()


def osim_point(body, p, origin=OSIM_ORIGIN):
    """A point of the OpenSim model in its spine frame, neutral pose (x forward, y up, z right);
    `origin`: another copy's body origins (the scaled one's: osim_frames(scale_factor)[0])."""
    if body == 'clavicle':
        c, s_ = math.cos(0.139626), math.sin(0.139626)
        x, y, z = p[0] * c + p[2] * s_, p[1], -p[0] * s_ + p[2] * c
        return (-0.010516 + x, 0.298824 + y, 0.019607 + z)
    o = origin[body]
    return (o[0] + p[0], o[1] + p[1], p[2])


def mapped_point(neck, body, p, side):
    """The OpenSim point in our model [mm, world at the neutral pose]: its offset from its body's
    lower joint, scaled by OSIM_SCALE, from our body's lower joint; y = -z (our y is left)."""
    q = osim_point(body, p)
    jb = OSIM_JOINT[body]
    jx, jz = neck.joint[OSIM_BODY[body]]
    s_ = neck.osim_scale * 1e3
    return (jx + s_ * (q[0] - jb[0]), -side * s_ * q[2], jz + s_ * (q[1] - jb[1]))


def path_length(points):
    return sum(math.dist(a, b) for a, b in zip(points, points[1:]))


CHAIN = ['T1', 'C7', 'C6', 'C5', 'C4', 'C3', 'C2', 'C1', 'head']


def curved_path(neck, points, bodies):
    """'Curved' muscle (van der Horst 2002): via points on every vertebra the straight line
    spans, on that line at the height of the vertebra's centre at the neutral pose (the neutral
    length is the straight one's), so that in flexion the path follows the spine rather than
    cutting across it."""
    (a, b), (ia, ib) = points, (CHAIN.index(bodies[0]), CHAIN.index(bodies[1]))
    out_p, out_b = [a], [bodies[0]]
    for body in CHAIN[ia + 1:ib]:
        z = neck.origin[body][2]
        u = (z - a[2]) / (b[2] - a[2])
        if 0 < u < 1:
            out_p.append(tuple(a[i] + u * (b[i] - a[i]) for i in range(3)))
            out_b.append(body)
    return out_p + [b], out_b + [bodies[1]]


def osim_neck_muscles(neck, excitation, tone=NO_TONE, passive=None, muscles=None):
    """Tissues for OSIM_MUSCLES (or `muscles`, in its frames), both sides: l_opt and l_ts scaled by
    our neutral path length over the OpenSim one, so that the normalised fibre length at the
    neutral pose is the model's."""
    out = []
    for name, fmax, lopt, lts, pts in (OSIM_MUSCLES if muscles is None else muscles):
        for side, tag in ((1, 'r'), (-1, 'l')):
            ours = [mapped_point(neck, b, p, side) for b, p in pts]
            theirs = [osim_point(b, p) for b, p in pts]
            k = path_length(ours) / (1e3 * path_length(theirs))
            pts_b = [OSIM_BODY[b] for b, _ in pts]
            if len(pts) == 2:
                ours, pts_b = curved_path(neck, ours, pts_b)
            out.append('  - name: %s_%s' % (name, tag))
            out.append('    type: muscle            # Mortensen et al. 2018 / Vasavada et al. 1998')
            out.append('    path:')
            for ob, q in zip(pts_b, ours):
                out.append('      - {body: %s, point: [%.1f mm, %.1f mm, %.1f mm]}' % ((ob,) + neck.local(ob, q)))
            # no passive tension at the neutral pose (it is the case's equilibrium, no gravity):
            # the tendon slack lengthened where the model's neutral fibre is longer than optimal
            lts_ours = max(k * lts, 1e-3 * path_length(ours) - k * lopt)
            out.append('    max_force: %g N' % fmax)
            out.append('    optimal_length: %.2f mm' % (1e3 * k * lopt))
            out.append('    tendon_slack: %.2f mm' % (1e3 * lts_ours))
            out.append(passive_line(fmax, passive))
            out.extend(activation_lines(excitation, tone))
    return out


# Excitation of every neck muscle in the muscle variants (assumed, see "Results" in
# docs/validation-headneck.md): none before the sled pulse (an unbalanced pre-tension would drift
# the head off its neutral pose, the case has no gravity to balance it), a reflex-like rise from
# 70 to 90 ms — 18 ms after the measured T1 x-acceleration first passes -1 g (51-53.5 ms) — to
# full excitation; activation then follows with tau_act = 10 ms. Chosen among the onsets and
# levels of that page's table by the corridor scores: it is fitted to the volunteers, not
# predicted.
MUSCLE_EXCITATION = '{type: smooth_step, start: 70 ms, end: 90 ms, to: 1}'
