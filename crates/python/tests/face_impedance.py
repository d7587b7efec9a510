"""tests/own_controller.rs's `FaceImpedance` in Python with numpy: a Jacobian-transpose
impedance of the leading face's centre F in the slot frame C (x radial, y thrust), gravity
and joint damping compensated from the controller's own model (`sim.model`, not the truth):
stiff, except about the radial axis (soft and heavily damped, so that the face turns flush on
the tilted ring) and along y once the tips touch (a force law: f_d against the tips, damped
relative to their speed, and an integral of the force error)."""
import numpy as np

EY = np.array([0.0, 1.0, 0.0])


def rotation_vector(r):
    """The rotation vector (axis times angle) of a rotation matrix (angles under pi)."""
    c = np.clip((np.trace(r) - 1.0) / 2.0, -1.0, 1.0)
    v = 0.5 * np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    s = np.linalg.norm(v)
    return v if s < 1e-12 else v * (np.arctan2(s, c) / s)


class FaceImpedance:
    # stiffness and damping of the C axes x, y, z, rx, ry, rz
    K = np.array([2e6, 2e6, 2e6, 5e3, 2e5, 2e5])
    D = np.array([1e5, 1e5, 1e5, 5e4, 2e4, 2e4])

    def __init__(self, sim):
        setup = sim.setup()
        self.model = sim.model
        self.damping = self.model.damping
        self.r_tf = setup["leading_face_centre_T"]
        self.f_d = setup["f_d_n"]
        self.dt = setup["period_s"]
        self.hold = None  # F's start, T's start orientation, C's axes
        self.bias = np.zeros(6)
        self.touched = False
        self.f_int = 0.0
        self.stroke = None

    def __call__(self, m):
        q, qd = m["q"], m["qd"]
        g = self.model.gravity(q)
        j = self.model.jacobian(q, "segment")
        p_t, r_t = self.model.frame_pose(q, "segment")
        _, r_s = self.model.frame_pose(q, "sensor")
        tw = j @ qd
        r, w = r_t @ self.r_tf, tw[3:]
        p_f, v_f = p_t + r, tw[:3] + np.cross(w, r)
        if self.hold is None:
            x = p_f - EY * p_f[1]
            x = x / np.linalg.norm(x)  # radial, off the tunnel axis W.y
            self.hold = (p_f, r_t, np.column_stack([x, EY, np.cross(x, EY)]))
        p0, r0, c = self.hold
        ct = c.T
        e = np.concatenate([ct @ (p0 - p_f), ct @ rotation_vector(r0 @ r_t.T)])
        v = np.concatenate([ct @ v_f, ct @ w])
        f_y = (ct @ (r_s @ m["ft_force"]))[1]  # the environment's force on the segment
        self.touched |= bool(f_y > 0.2 * self.f_d)
        k, d = self.K, self.D
        if not self.touched:
            self.bias += k * e * self.dt / 0.5  # integral time 0.5 s
        u = k * e - d * v + self.bias
        s = float(np.mean(m["strokes"])) if len(m["strokes"]) else 0.0
        v_tip = (s - (s if self.stroke is None else self.stroke)) / self.dt
        self.stroke = s
        if self.touched:
            self.f_int += 5.0 * (self.f_d - f_y) * self.dt  # integral gain 5 /s
            u[1] = -self.f_d - self.f_int - d[1] * (v[1] - v_tip)
        # the wrench on the segment at F, moved to T, through J^T
        f = c @ u[:3]
        wrench = np.concatenate([f, c @ u[3:] + np.cross(r, f)])
        return g + self.damping * qd + j.T @ wrench
