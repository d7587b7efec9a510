#!/usr/bin/env python3
"""Writes tests/bad_inputs/: malformed scenarios, sweeps and URDFs, one defect each, and
cases.tsv (file, command, expected message part). Run from the crate root; the URDF
variants are derived from models/erector.urdf so they stay in step with it."""
import os

D = "tests/bad_inputs"
HEAD = 'name = "bad"\nurdf = "../../models/erector.urdf"\n'
cases = []  # (file, command, expected)


def sc(fname, body, want, head=HEAD):
    open(f"{D}/{fname}", "w").write(head + body)
    cases.append((fname, "check", want))


sc("sc_unknown_key.toml", "[ring]\nrot_x_ra = 0.1\n", "unknown key `rot_x_ra`: did you mean `rot_x_rad`?")
sc("sc_unknown_table.toml", "[sensors]\nlowpass_hz = 1.0\n", "unknown key `sensors`: did you mean `sensor`?")
sc("sc_wrong_type.toml", '[sim]\ndt_s = "fast"\n', 'line 4, column 8: sim.dt_s: invalid type: string "fast", expected f64')
sc("sc_syntax.toml", "[sim\ndt_s = 1\n", "line 3")
sc("sc_r1_above_r2.toml", "[segment]\nr1_m = 2.6\n", "segment.r2_m = 2.5: must be > segment.r1_m (2.6)")
sc("sc_phi_400.toml", "[segment]\nphi_deg = 400.0\n", "segment.phi_deg = 400: must be in (0, 360)")
sc("sc_phi_zero.toml", "[segment]\nphi_deg = 0.0\n", "segment.phi_deg = 0: must be in (0, 360)")
sc("sc_dt_negative.toml", "[sim]\ndt_s = -0.001\n", "sim.dt_s = -0.001: must be finite and > 0")
sc("sc_mass_nan.toml", "[segment]\nmass_kg = nan\n", "segment.mass_kg = NaN: must be finite and > 0")
sc("sc_t_end_inf.toml", "[sim]\nt_end_s = inf\n", "sim.t_end_s = inf: must be finite and > 0")
sc("sc_mass_zero.toml", "[segment]\nmass_kg = 0.0\n", "segment.mass_kg = 0: must be finite and > 0")
sc("sc_stiffness_zero.toml", "[cylinders]\nstiffness_n_m = 0.0\n", "cylinders.stiffness_n_m = 0: must be finite and > 0")
sc("sc_rate_not_multiple.toml", "[controller]\nrate_hz = 300.0\n", "controller.rate_hz = 300: the controller period must be a whole multiple of sim.dt_s")
sc("sc_unstable_position.toml", "[controller.position]\nd_l = 3000.0\n", "controller.position.p_l/d_l: p = 10, d = 3000 (per unit mass) make the loop unstable")
sc("sc_unstable_impedance.toml", "[controller.impedance]\nm_oi = 1.0\n", "controller.impedance.p_oi/d_oi/m_oi: p = 100, d = 50000 (per unit mass) make the loop unstable")
sc("sc_negative_gain.toml", "[controller.position]\np_o = -1.0\n", "controller.position.p_o/d_o: p = -1")
sc("sc_negative_force_gain.toml", "[controller.force]\np_i = -0.1\n", "controller.force.p_i = -0.1: must be >= 0")
sc("sc_bad_contact.toml", 'contact = "rigid"\n', "unknown variant `rigid`, expected `engine` or `analytic`")
sc("sc_bad_law.toml", '[controller.laws]\nx = "position"\ny = "force"\nz = "impedance"\nrx = "impedance"\nry = "position"\nrz = "stiff"\n', "unknown variant `stiff`")
sc("sc_missing_urdf.toml", "", "nonexistent.urdf", head='name = "bad"\nurdf = "nonexistent.urdf"\n')
sc("sc_missing_name.toml", "", "missing field `name`", head='urdf = "../../models/erector.urdf"\n')
sc("sc_dob_too_fast.toml", "[controller]\ndob_hz = 100.0\n", "controller.dob_hz = 100: must be in [0, controller.rate_hz / 20 = 50]")
sc("sc_fault_tip_index.toml", "[faults.tip_retreat]\nenabled = true\ntips = [7]\n", "faults.tip_retreat.tips: index 7 is not an acting cylinder (2 act on the segment: 0..1)")
sc("sc_fault_duration.toml", "[faults.ft_dropout]\nenabled = true\nduration_s = -1.0\n", "faults.ft_dropout.duration_s = -1: must be finite and > 0")
sc("sc_fault_glitch_joint.toml", "[faults.encoder_glitch]\njoint = 0\n", "faults.encoder_glitch.joint = 0: must be 1..6")
sc("sc_fault_kind.toml", '[faults.ft_dropout]\nkind = "garbled"\n', "unknown variant `garbled`, expected `nan` or `frozen`")
sc("sc_fault_unknown.toml", "[faults.tip_jam]\nenabled = true\n", "unknown key `tip_jam`")
sc("sc_dropout_probability.toml", "[sensor]\ndropout_probability = 1.5\n", "sensor.dropout_probability = 1.5: must be in [0, 1]")
sc("sc_noise_negative.toml", "[sensor]\nnoise_force_n = -1.0\n", "sensor.noise_force_n = -1: must be finite and >= 0")
sc("sc_pieces_zero.toml", "[segment]\npieces = 0\n", "segment.pieces = 0: must be >= 1")
sc("sc_width_huge.toml", "[segment]\nw_m = 1e308\n", "segment.w_m = 100000000")
sc("sc_sensor_link.toml", '[robot]\nsensor_link = "nosuch"\n', "robot.sensor_link: link 'nosuch' is not in the URDF")
sc("sc_q_start_length.toml", "[robot]\nq_start = [0.1]\n", "robot.q_start has 1 values for the 6 joints after the first")
sc("sc_timeout_zero.toml", "[controller]\nft_timeout_s = 0.0\n", "controller.ft_timeout_s = 0: must be finite and > 0")
sc("sc_urdf_cycle.toml", "", "bad_cycle.urdf", head='name = "bad"\nurdf = "../urdf/bad_cycle.urdf"\n')

# sweeps (their base is the shipped paper scenario)
SW = 'name = "bad_sweep"\nbase = "../../scenarios/paper.toml"\n'


def sw(fname, body, want, head=SW):
    sc(fname, body, want, head)


sw("sw_unknown_param.toml", '[[param]]\nkey = "ring.rot_q_rad"\nvalues = [0.0, 0.1]\n', "ring.rot_q_rad")
sw("sw_empty_values.toml", '[[param]]\nkey = "ring.rot_x_rad"\nvalues = []\n', "ring.rot_x_rad")
sw("sw_steps_zero.toml", '[[param]]\nkey = "ring.rot_x_rad"\nrange = [0.0, 0.1]\nsteps = 0\n', "steps")
sw("sw_missing_base.toml", '[[param]]\nkey = "ring.rot_x_rad"\nvalues = [0.0]\n', "nosuch.toml", head='name = "bad_sweep"\nbase = "nosuch.toml"\n')
sw("sw_bad_base.toml", '[[param]]\nkey = "ring.rot_x_rad"\nvalues = [0.0]\n', "sc_phi_400.toml", head='name = "bad_sweep"\nbase = "sc_phi_400.toml"\n')
sw("sw_unknown_key.toml", 'runs_per_pt = 2\n[[param]]\nkey = "ring.rot_x_rad"\nvalues = [0.0]\n', "unknown key `runs_per_pt`: did you mean `runs_per_point`?")
sw("sw_no_params.toml", "runs_per_point = 2\n", "no [[param]]")  # a sweep key, no parameters
sw("sw_value_out_of_range.toml", '[[param]]\nkey = "segment.phi_deg"\nvalues = [44.0, 500.0]\n', "segment.phi_deg = 500: must be in (0, 360)")

# URDFs derived from the shipped model
base = open("models/erector.urdf").read()


def urdf(fname, text, want, cmd="model check"):
    open(f"{D}/{fname}", "w").write(text)
    cases.append((fname, cmd, want))


def rep(old, new):
    assert base.count(old) == 1, old
    return base.replace(old, new)


urdf("urdf_no_sensor_link.urdf",
     rep('<joint name="sensor_mount" type="fixed">\n    <parent link="head_yaw"/><child link="sensor"/>',
         '<joint name="sensor_mount" type="fixed">\n    <parent link="head_yaw"/><child link="sensor_disc"/>')
     .replace('<link name="sensor">', '<link name="sensor_disc">')
     .replace('<parent link="sensor"/><child link="segment"/>', '<parent link="sensor_disc"/><child link="segment"/>'),
     "robot.sensor_link: link 'sensor' is not in the URDF", cmd="scenario")
# five movable joints: none locked by default, five free
urdf("urdf_five_joints.urdf", rep('<joint name="q6_yaw" type="revolute">', '<joint name="q6_yaw" type="fixed">')
     .replace('<joint name="q5_pitch" type="revolute">', '<joint name="q5_pitch" type="fixed">'),
     "has 5 movable joints, 5 free besides the locked ones []: the erector controller needs at least 6 free joints", cmd="scenario")
urdf("urdf_unknown_joint_type.urdf", rep('<joint name="q4_roll" type="revolute">', '<joint name="q4_roll" type="weird">'),
     "invalid URDF/XML")
urdf("urdf_inf_mass.urdf", rep('<mass value="120"/>', '<mass value="inf"/>'), "link 'head_pitch': mass inf")
urdf("urdf_no_links.urdf", '<?xml version="1.0"?>\n<robot name="empty">\n</robot>\n', "no links")
urdf("urdf_not_xml.urdf", "\x00\x01this is not XML at all {]\n", "invalid URDF/XML")
urdf("urdf_missing_child.urdf", rep('<parent link="head_pitch"/><child link="head_yaw"/>', '<parent link="head_pitch"/><child link="head_yawn"/>'),
     "joint 'q6_yaw': child link 'head_yawn' does not exist")
urdf("urdf_negative_inertia.urdf", rep('ixx="3.125" ixy="0" ixz="0" iyy="3.125" iyz="0" izz="5"', 'ixx="-3.125" ixy="0" ixz="0" iyy="3.125" iyz="0" izz="5"'),
     "link 'head_pitch': inertia tensor is not positive definite")
urdf("urdf_effort_negative.urdf", rep('<limit lower="-0.3" upper="0.3" effort="20000" velocity="0.3"/>\n    <dynamics damping="100"/>\n  </joint>\n  <link name="head_yaw">',
                                      '<limit lower="-0.3" upper="0.3" effort="-5" velocity="0.3"/>\n    <dynamics damping="100"/>\n  </joint>\n  <link name="head_yaw">'),
     "joint 'q6_yaw': effort limit -5 must be >= 0")

# the URDF cases that need the scenario (segment/sensor links, joint count) get one
for i, (f, cmd, want) in enumerate(cases):
    if cmd == "scenario":
        s = f.replace(".urdf", ".toml")
        open(f"{D}/{s}", "w").write(f'name = "bad"\nurdf = "{f}"\n')
        cases[i] = (s, "check", want)

with open(f"{D}/cases.tsv", "w") as out:
    out.write("# file\tcommand\texpected part of the one-line message (generated by tools/gen_bad_inputs.py)\n")
    for f, cmd, want in cases:
        out.write(f"{f}\t{cmd}\t{want}\n")
print(len(cases), "cases")
