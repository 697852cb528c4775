"""Torsional network of the driveline: bodies, kinematic constraints per mode, shafts, units.

Formulation
-----------
The driveline is a set of rotating bodies (nodes) joined by rigid kinematic constraints (gear
meshes, differentials, locks, a stuck clutch) and by elastic shafts (eq. 4.92). In each
discrete mode (clutch slipping/stuck x gear N, 1..5) the body speeds are linear in a set of
independent speeds, ``w = G q``. Coordinates are of two kinds:

* massive coordinates ``q_m``: their reduced inertia ``M = G_m^T J G_m`` is positive definite,
  and ``M dq_m/dt = G_m^T tau`` (tau: every torque acting on the bodies);
* massless coordinates ``q_0`` (the relative motion of a differential whose output bodies
  carry no inertia): the algebraic torque balance ``G_0^T tau = 0`` fixes their speed.

Lumping (stiffness of the fixed-step integrator): a 0.001 kg m^2 body between 7200 N m/rad,
50 N m s/rad shafts has c/J = 5e4 1/s, far outside RK4's stability region at 1 ms. Therefore
the small shaft inertias of appendix A.1.9 are lumped into their neighbours: each axle
shaft's inertia into its wheel, each propeller shaft's into its axle-differential pinion,
the gearbox-to-centre shaft's into the gearbox output; the differential side gears (and the
centre differential outputs) are massless, their speeds following from the torque balance.
The differential inertias of A.1.9 turn with their carriers (crown wheel speed).

Node and shaft indices are module constants; wheel bodies are ``N_WHEEL[0..3]`` (FL, FR, RL,
RR).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from awdcli.drivetrain.layout import LayoutSpec

# node indices
N_ENGINE, N_GB_IN, N_GB_OUT, N_CENTRE, N_TC_IN, N_CF, N_CR = 0, 1, 2, 3, 4, 5, 6
N_PINION_F, N_DIFF_F, N_SIDE_FL, N_SIDE_FR = 7, 8, 9, 10
N_PINION_R, N_DIFF_R, N_SIDE_RL, N_SIDE_RR = 11, 12, 13, 14
N_WHEEL = (15, 16, 17, 18)
N_NODES = 19
NODE_NAMES = (
    "engine", "gearbox_input", "gearbox_output", "centre_carrier", "transfer_input",
    "centre_front_output", "centre_rear_output", "front_pinion", "front_carrier",
    "front_left_side_gear", "front_right_side_gear", "rear_pinion", "rear_carrier",
    "rear_left_side_gear", "rear_right_side_gear", "wheel_FL", "wheel_FR", "wheel_RL",
    "wheel_RR",
)

# shaft indices (fixed slots; an absent shaft carries no torque)
SHAFT_NAMES = ("gb_to_centre", "front_prop", "rear_prop", "axle_FL", "axle_FR", "axle_RL", "axle_RR")
N_SHAFTS = 7
_SHAFT_ENDS = (
    (N_GB_OUT, N_TC_IN), (N_CF, N_PINION_F), (N_CR, N_PINION_R),
    (N_SIDE_FL, N_WHEEL[0]), (N_SIDE_FR, N_WHEEL[1]), (N_SIDE_RL, N_WHEEL[2]),
    (N_SIDE_RR, N_WHEEL[3]),
)

# unit positions
UNIT_POSITIONS = ("centre", "front", "rear")
# modes: 2 * (n_gears + 1), gear 0 is neutral; the number of forward gears comes from the
# vehicle file (five for the R380 gearbox)


def mode_index(gear: int, clutch_locked: bool) -> int:
    """Discrete mode index: 2 * gear + clutch_locked (gear 0 is neutral)."""
    return 2 * int(gear) + int(bool(clutch_locked))


class NetworkParams(NamedTuple):
    """Arrays of the torsional network (SI), one slice per discrete mode.

    Attributes
    ----------
    inertia : (N_NODES,) node inertias [kg m^2] (0 for massless or absent bodies)
    massive_nodes : (nM,) int, nodes whose speeds are states, in state order
    G : (n_modes, N_NODES, nq_max) node speed per independent speed [-]
    nqm, nq0 : (n_modes,) int, number of massive / massless coordinates (massless after massive)
    Minv : (n_modes, nq_max, nq_max) inverse reduced inertia of the massive coordinates [1/(kg m^2)]
    Pm : (n_modes, nq_max, nM) maps massive node speeds to massive coordinates [-]
    shaft_a, shaft_b : (N_SHAFTS,) int, upstream / downstream node of each shaft
    shaft_present : (N_SHAFTS,) bool
    shaft_k : stiffness [N m/rad]; shaft_c : damping [N m s/rad]
    shaft_offset : initial twist offset [rad]; shaft_backlash : total free play [rad]
    unit_a, unit_b : (nU,) int nodes of each torque unit (torque acts to reduce w_a - w_b)
    unit_pos : (nU,) int position index into UNIT_POSITIONS
    gear_ratio : (n_gears+1,) ratio of gearbox input to output speed (index 0 unused) [-]
    gear_eff : (n_gears+1,) gear mesh efficiency [-]
    transfer_ratio : transfer box input / centre carrier speed [-]
    scratch : work space of the drivetrain kernels, of length
        :func:`awdcli.drivetrain.kernel.scratch_size` (set by the builder; its values mean
        nothing between calls)
    """

    inertia: np.ndarray
    massive_nodes: np.ndarray
    G: np.ndarray
    nqm: np.ndarray
    nq0: np.ndarray
    Minv: np.ndarray
    Pm: np.ndarray
    shaft_a: np.ndarray
    shaft_b: np.ndarray
    shaft_present: np.ndarray
    shaft_k: np.ndarray
    shaft_c: np.ndarray
    shaft_offset: np.ndarray
    shaft_backlash: np.ndarray
    unit_a: np.ndarray
    unit_b: np.ndarray
    unit_pos: np.ndarray
    gear_ratio: np.ndarray
    gear_eff: np.ndarray
    transfer_ratio: float
    scratch: np.ndarray


class _Coords:
    """Collects node speed rows over independent coordinates during construction."""

    def __init__(self) -> None:
        self.rows: dict[int, dict[int, float]] = {}
        self.massless: list[bool] = []

    def new(self, node: int, massless: bool = False) -> int:
        j = len(self.massless)
        self.massless.append(massless)
        self.rows[node] = {j: 1.0}
        return j

    def same(self, node: int, src: int, factor: float = 1.0) -> None:
        self.rows[node] = {j: v * factor for j, v in self.rows[src].items()}

    def slip(self, node: int) -> None:
        """Add a massless coordinate: the node's speed relative to what it was given."""
        s = len(self.massless)
        self.massless.append(True)
        self.rows[node] = dict(self.rows[node])
        self.rows[node][s] = 1.0

    def diff(self, carrier: int, out_a: int, out_b: int, split_a: float, locked: bool) -> None:
        """Differential: w_c = f w_a + (1 - f) w_b (eq. 4.86, 6.17); locked: w_a = w_b = w_c (4.90)."""
        if locked:
            self.same(out_a, carrier)
            self.same(out_b, carrier)
            return
        s = len(self.massless)
        self.massless.append(True)
        base = self.rows[carrier]
        self.rows[out_a] = dict(base)
        self.rows[out_a][s] = 1.0 - split_a
        self.rows[out_b] = dict(base)
        self.rows[out_b][s] = -split_a

    def matrix(self) -> tuple[np.ndarray, int, int]:
        order = [j for j, m in enumerate(self.massless) if not m] + [
            j for j, m in enumerate(self.massless) if m]
        col = {j: i for i, j in enumerate(order)}
        G = np.zeros((N_NODES, len(order)))
        for node, row in self.rows.items():
            for j, v in row.items():
                G[node, col[j]] += v
        n0 = sum(self.massless)
        return G, len(order) - n0, n0


def _mode_coords(layout: LayoutSpec, gear: int, locked: bool, gear_ratio, transfer_ratio,
                 axle_ratio_f, axle_ratio_r) -> _Coords:
    c = _Coords()
    c.new(N_GB_OUT)
    if gear > 0:
        c.same(N_GB_IN, N_GB_OUT, gear_ratio[gear])  # eq. 4.84: w_in = i_g w_out
    else:
        c.new(N_GB_IN)
    if locked:
        c.same(N_ENGINE, N_GB_IN)  # eq. 4.82: stuck clutch, one axis
    else:
        c.new(N_ENGINE)
    c.new(N_CENTRE)
    c.same(N_TC_IN, N_CENTRE, transfer_ratio)
    cen = layout.centre
    if layout.drive == "fwd":
        c.same(N_CF, N_CENTRE)
    elif layout.drive == "rwd":
        c.same(N_CR, N_CENTRE)
    elif cen.type == "vc":
        # viscous coupling transmission (fig. 6.4): rear output driven directly, the front
        # propeller shaft only through the coupling (eq. 6.27)
        c.same(N_CR, N_CENTRE)
        c.same(N_CF, N_CENTRE)
        c.slip(N_CF)
    else:
        c.diff(N_CENTRE, N_CF, N_CR, cen.split_front, cen.type == "locked")
    for driven, pos, pinion, carrier, left, right, ratio, (wl, wr) in (
        (layout.front_driven, layout.front, N_PINION_F, N_DIFF_F, N_SIDE_FL, N_SIDE_FR,
         axle_ratio_f, N_WHEEL[:2]),
        (layout.rear_driven, layout.rear, N_PINION_R, N_DIFF_R, N_SIDE_RL, N_SIDE_RR,
         axle_ratio_r, N_WHEEL[2:]),
    ):
        if driven:
            c.new(pinion)
            c.same(carrier, pinion, 1.0 / ratio)  # crown wheel turns 1/i_d of the pinion
            c.diff(carrier, left, right, pos.split_front, pos.type == "locked")
        c.new(wl)
        c.new(wr)
    return c


def build_network(layout: LayoutSpec, inertia: np.ndarray, shaft_k, shaft_c, shaft_offset,
                  shaft_backlash, gear_ratio, gear_eff, transfer_ratio, axle_ratio_f,
                  axle_ratio_r) -> NetworkParams:
    """Assemble :class:`NetworkParams` for a layout.

    Parameters
    ----------
    layout : LayoutSpec
    inertia : (N_NODES,) lumped node inertias [kg m^2]; entries of absent bodies are ignored
    shaft_k, shaft_c, shaft_offset, shaft_backlash : (N_SHAFTS,) [N m/rad], [N m s/rad], [rad], [rad]
    gear_ratio, gear_eff : (n_gears+1,) (index 0 neutral) [-]
    transfer_ratio, axle_ratio_f, axle_ratio_r : speed ratios [-]
    """
    modes = [_mode_coords(layout, g, lk, gear_ratio, transfer_ratio, axle_ratio_f, axle_ratio_r)
             for g in range(len(gear_ratio)) for lk in (False, True)]
    n_modes = len(modes)
    present = np.zeros(N_NODES, dtype=bool)
    for node in modes[0].rows:
        present[node] = True
    J = np.where(present, np.asarray(inertia, dtype=float), 0.0)
    massive = np.array([n for n in range(N_NODES) if J[n] > 0.0], dtype=np.int64)
    mats = [m.matrix() for m in modes]
    nq_max = max(G.shape[1] for G, _, _ in mats)
    nM = len(massive)
    Gall = np.zeros((n_modes, N_NODES, nq_max))
    Minv = np.zeros((n_modes, nq_max, nq_max))
    Pm = np.zeros((n_modes, nq_max, nM))
    nqm = np.zeros(n_modes, dtype=np.int64)
    nq0 = np.zeros(n_modes, dtype=np.int64)
    for k, (G, m, n0) in enumerate(mats):
        Gall[k, :, : G.shape[1]] = G
        nqm[k], nq0[k] = m, n0
        Gm = G[:, :m]
        M = Gm.T @ (J[:, None] * Gm)
        Minv[k, :m, :m] = np.linalg.inv(M)
        Pm[k, :m, :] = np.linalg.pinv(Gm[massive, :])
        if n0:
            G0 = G[:, m:]
            if np.any(np.abs(J[:, None] * G0) > 0):
                raise ValueError("a massless coordinate moves a body with inertia")
            support = [set(np.nonzero(G0[:, j])[0]) for j in range(n0)]
            for i in range(n0):
                for j in range(i + 1, n0):
                    if support[i] & support[j]:
                        raise ValueError("massless coordinates must move disjoint bodies")
    shaft_a = np.array([a for a, _ in _SHAFT_ENDS], dtype=np.int64)
    shaft_b = np.array([b for _, b in _SHAFT_ENDS], dtype=np.int64)
    sp = np.array([present[a] and present[b] for a, b in _SHAFT_ENDS], dtype=bool)
    units_a, units_b, units_pos = [], [], []
    for ipos, (name, pos) in enumerate(zip(UNIT_POSITIONS, (layout.centre, layout.front, layout.rear))):
        if not pos.has_unit:
            continue
        if name == "centre":
            if layout.drive != "awd":
                continue
            a, b = {"vc": (N_CENTRE, N_CF), "lsd_ss": (N_CF, N_CR), "lsd_sc": (N_CF, N_CENTRE),
                    "planetary": (N_CF, N_CR)}[pos.type]
        else:
            driven = layout.front_driven if name == "front" else layout.rear_driven
            if not driven:
                continue
            left, right, carrier = ((N_SIDE_FL, N_SIDE_FR, N_DIFF_F) if name == "front"
                                    else (N_SIDE_RL, N_SIDE_RR, N_DIFF_R))
            a, b = (left, carrier) if pos.type == "lsd_sc" else (left, right)
        units_a.append(a)
        units_b.append(b)
        units_pos.append(ipos)
    return NetworkParams(
        inertia=J, massive_nodes=massive, G=Gall, nqm=nqm, nq0=nq0, Minv=Minv, Pm=Pm,
        shaft_a=shaft_a, shaft_b=shaft_b, shaft_present=sp,
        shaft_k=np.asarray(shaft_k, float) * sp, shaft_c=np.asarray(shaft_c, float) * sp,
        shaft_offset=np.asarray(shaft_offset, float), shaft_backlash=np.asarray(shaft_backlash, float),
        unit_a=np.array(units_a, dtype=np.int64), unit_b=np.array(units_b, dtype=np.int64),
        unit_pos=np.array(units_pos, dtype=np.int64),
        gear_ratio=np.asarray(gear_ratio, float), gear_eff=np.asarray(gear_eff, float),
        transfer_ratio=float(transfer_ratio),
        scratch=np.zeros(0),
    )
