"""Foot locking: planted paws stay where they touched down, by two-bone IK on each limb chain.

For every contact (a run of frames in which a paw is planted) the paw joint gets one world anchor: where the
free gait puts it at mid-contact (x, y), at the height that puts the pad on the ground (z = the rest paw joint's
height above its lowest paw vertex). On each planted frame the limb's flexion at two joints (shoulder + elbow
in front, hip + stifle behind; y = flexion, :mod:`animallift.synth.pose_limits`) and the upper joint's abduction
(x, against the spine's sway) are solved by Levenberg-Marquardt so the paw joint reaches the anchor, and the paw is turned back to its rest orientation (pad flat). Between contacts
the correction (IK angles − free angles) is eased from the last planted frame to the next, so the swing has no
jump at lift-off or touch-down. Frame: canonical (+X forward, +Z up, ground z = 0), metres.
"""
from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from animallift.anim.rig import Rig
from animallift.canon.lbs import joint_transforms_np
from animallift.canon.skeleton import JOINT_INDEX
from animallift.synth.pose_limits import clamp

# per paw (LF, RF, LH, RH): the two IK joints (upper, middle), the joint above the paw, the paw joint
LIMBS = tuple(
    tuple(JOINT_INDEX[side + n] for n in names)
    for side, names in (("L", ("Leg1", "Leg2", "Leg3", "Foot")), ("R", ("Leg1", "Leg2", "Leg3", "Foot")),
                        ("L", ("LegBack1", "LegBack2", "LegBack3", "FootBack")),
                        ("R", ("LegBack1", "LegBack2", "LegBack3", "FootBack")))
)


def pad_heights(rig: Rig) -> np.ndarray:
    """Height [4] of each rest paw joint above the lowest vertex it (mostly) carries: the paw joint's z when
    the paw stands flat on the ground."""
    top = np.argmax(rig.weights, axis=1)
    out = np.empty(4)
    for k, limb in enumerate(LIMBS):
        vs = top == limb[3]
        low = rig.vertices[vs, 2].min() if vs.any() else rig.vertices[:, 2].min()
        out[k] = rig.joints[limb[3], 2] - low
    return out


def contact_runs(planted: np.ndarray, loop: bool) -> list[np.ndarray]:
    """Runs of consecutive True frames of ``planted`` [T] as unwrapped frame indices (a loop's run that crosses
    the end continues past T-1: T, T+1, …)."""
    t_n = len(planted)
    if planted.all():
        return [np.arange(t_n)]
    runs, t = [], 0
    start = int(np.argmin(planted)) if loop else 0          # begin on a swing frame so no run is cut in two
    idx = (np.arange(t_n) + start) if loop else np.arange(t_n)
    while t < t_n:
        if not planted[idx[t] % t_n]:
            t += 1
            continue
        s = t
        while t < t_n and planted[idx[t] % t_n]:
            t += 1
        runs.append(idx[s:t])
    return runs


def _paw_world(rig: Rig, poses: np.ndarray, limb: tuple) -> tuple[np.ndarray, np.ndarray]:
    world = joint_transforms_np(rig.joints, poses)
    return world[:, limb[3], :3, 3], world[:, limb[2], :3, :3]


def _reach_error(rig: Rig, p: np.ndarray, limb: tuple, targets: np.ndarray, axes: list) -> tuple[np.ndarray, np.ndarray]:
    base, _ = _paw_world(rig, p, limb)
    return base, (targets - base)[:, axes]


def solve_limb(rig: Rig, poses: np.ndarray, limb: tuple, targets: np.ndarray, iters: int = 16,
               flat: bool = True) -> np.ndarray:
    """Levenberg-Marquardt on ``limb``'s upper joint (flexion y and abduction x) and middle joint (flexion y)
    so the paw joint of each pose [B,35,3] (zero translation) reaches ``targets`` [B,3] (x, y, z; with
    ``flat=False`` only x and z, the swing keeps its own lateral path). A step is kept only where it brings the
    paw closer, so an out-of-reach target leaves the leg at its closest, not flailing; then, if ``flat``, the
    paw is set flat (world orientation = rest). Returns the poses [B,35,3]."""
    p = clamp(np.array(poses, dtype=np.float64)).astype(np.float64)
    dofs = [(limb[0], 1), (limb[1], 1)] + ([(limb[0], 0)] if flat else [])
    axes = [0, 1, 2] if flat else [0, 2]
    eps = 1e-4
    lam = np.full(len(p), 1e-3)
    base, r = _reach_error(rig, p, limb, targets, axes)
    err = np.einsum("bk,bk->b", r, r)
    n = len(dofs)
    for _ in range(iters):
        q = np.repeat(p[None], n, axis=0)                                 # one FK call for all n columns
        for i, (j, ax) in enumerate(dofs):
            q[i, :, j, ax] += eps
        moved = _paw_world(rig, q.reshape(-1, *p.shape[1:]), limb)[0].reshape(n, len(p), 3)
        jac = np.transpose(((moved - base[None]) / eps)[..., axes], (1, 2, 0))   # [B,len(axes),n]
        jtj = np.einsum("bki,bkj->bij", jac, jac)
        jtj = jtj + lam[:, None, None] * (np.eye(n) * (1.0 + np.trace(jtj, axis1=1, axis2=2))[:, None, None])
        step = np.linalg.solve(jtj, np.einsum("bki,bk->bi", jac, r)[..., None])[..., 0]
        step = np.clip(step, -0.25, 0.25)
        cand = p.copy()
        for i, (j, ax) in enumerate(dofs):
            cand[:, j, ax] += step[:, i]
        cand = clamp(cand).astype(np.float64)
        c_base, c_r = _reach_error(rig, cand, limb, targets, axes)
        c_err = np.einsum("bk,bk->b", c_r, c_r)
        better = c_err < err
        p[better], base[better], r[better], err[better] = cand[better], c_base[better], c_r[better], c_err[better]
        lam = np.where(better, lam * 0.3, lam * 10.0)
    if not flat:
        return p
    _, parent_rot = _paw_world(rig, p, limb)
    p[:, limb[3]] = Rotation.from_matrix(np.transpose(parent_rot, (0, 2, 1))).as_rotvec()
    return clamp(p).astype(np.float64)


def contact_patch(rig: Rig, poses: np.ndarray, limb: tuple, share: float = 0.3) -> np.ndarray:
    """Horizontal offset [B,2] of the paw's contact patch (centroid of its lowest ``share`` of vertices, the
    vertices whose strongest influence is the paw joint) from the paw joint, per pose [B,35,3]."""
    from animallift.canon.lbs import skinning_transforms_np

    vs = np.flatnonzero(np.argmax(rig.weights, axis=1) == limb[3])
    if not len(vs):
        return np.zeros((len(poses), 2))
    a = skinning_transforms_np(rig.joints, poses)[..., :3, :]                         # [B,35,3,4]
    w = rig.weights[vs].astype(np.float64)
    blended = np.einsum("nj,bjac->bnac", w, a)
    v = np.einsum("bnac,nc->bna", blended[..., :3], rig.vertices[vs]) + blended[..., 3]
    low = np.argsort(v[..., 2], axis=1)[:, :max(1, int(round(share * len(vs))))]
    centre = np.take_along_axis(v, low[..., None], axis=1)[..., :2].mean(axis=1)
    paw, _ = _paw_world(rig, poses, limb)
    return centre - paw[:, :2]


def _ease(x: np.ndarray) -> np.ndarray:
    return x * x * (3.0 - 2.0 * x)


def lock_feet(rig: Rig, poses: np.ndarray, trans: np.ndarray, planted: np.ndarray, *, loop: bool,
              cycle_shift: np.ndarray | None = None, clearance: float = 0.0, swing: str = "curve",
              lift_power: float = 0.5, continuous: bool = False) -> np.ndarray:
    """Poses [T,35,3] whose planted paws (``planted`` [T,4]) stay on their contact's anchor, with ``trans``
    [T,3] the root translation per frame. ``cycle_shift`` [3]: how far a loop's root moves in one pass of the
    clip (frame T = frame 0 + shift), so a contact across the loop's end keeps one anchor. Between two contacts
    the limb follows :func:`_follow_swings` (``swing="curve"``; the pad ``clearance`` metres up at mid-swing), or
    (``swing="ik"``, the gallop: a stance of 3 frames at 24 fps, where the curve lets the paw skim the ground at
    lift-off) the eased correction lifted by IK (:func:`_clear_swing`, profile sin(π s)^``lift_power``) and
    diffused (:func:`_smooth_swing`). ``continuous``: solve a contact's frames in order, each seeded with the
    frame before (:func:`_solve_in_order`; a sit or lie folds the legs far from the blended pose)."""
    poses = np.asarray(poses, dtype=np.float64)
    t_n = len(poses)
    shift = np.zeros(3) if cycle_shift is None else np.asarray(cycle_shift, np.float64)
    pads = pad_heights(rig)
    out = poses.copy()
    for k, limb in enumerate(LIMBS):
        runs = contact_runs(planted[:, k], loop)
        if not runs:
            continue
        joints = list(limb)
        delta = np.zeros((t_n, len(joints), 3))
        known = np.zeros(t_n, bool)
        free_paw, _ = _paw_world(rig, poses, limb)
        anchors = []
        for run in runs:
            frames = run % t_n
            wraps = (run // t_n)[:, None]
            world = free_paw[frames] + trans[frames] + wraps * shift
            anchor = world[len(run) // 2].copy()
            anchor[2] = pads[k]
            anchors.append(anchor)
            targets = anchor[None] - trans[frames] - wraps * shift
            flat = not (continuous and k >= 2)
            solved = (_solve_in_order(rig, poses[frames], limb, targets, flat) if continuous
                      else solve_limb(rig, poses[frames], limb, targets))
            for _ in range(2):
                # the contact patch (the paw's lowest vertices) rolls a little around the paw joint as the leg
                # turns over it: hold the patch, not the joint, on the anchor
                patch = contact_patch(rig, solved, limb)                      # [B,2] patch − joint, x/y
                fix = np.zeros_like(targets)
                fix[:, :2] = patch - patch[len(run) // 2]
                solved = solve_limb(rig, solved, limb, targets - fix, flat=flat)
            if continuous:
                solved = _limit_steps(solved, limb)
            delta[frames] = solved[:, joints] - poses[frames][:, joints]
            known[frames] = True
        # swing: ease the correction from the last planted frame to the next one (cyclically for a loop); the
        # limb's swing joints are then replaced by _follow_swings' curve
        idx = np.flatnonzero(known)
        for t in np.flatnonzero(~known):
            before, after = idx[idx < t], idx[idx > t]
            if loop:
                prev = before[-1] if len(before) else idx[-1] - t_n
                nxt = after[0] if len(after) else idx[0] + t_n
            else:
                prev = before[-1] if len(before) else None
                nxt = after[0] if len(after) else None
            if prev is None or nxt is None:
                delta[t] = delta[nxt if prev is None else prev]
                continue
            w = _ease(np.array((t - prev) / (nxt - prev)))
            delta[t] = (1 - w) * delta[prev % t_n] + w * delta[nxt % t_n]
        out[:, joints] = poses[:, joints] + delta
        if swing == "curve":
            out = _follow_swings(rig, out, poses, trans, runs, limb, pads[k], loop, t_n, shift, clearance)
            continue
        for _ in range(2):   # lift the swing, spread the lift over the swing frames, lift what the spreading lowered
            out = _clear_swing(rig, out, trans, runs, k, limb, pads[k], loop, t_n, clearance, lift_power)
            out = _smooth_swing(out, runs, joints, t_n, loop)
        out = _clear_swing(rig, out, trans, runs, k, limb, pads[k], loop, t_n, clearance, lift_power)
    return clamp(out).astype(np.float64)


def _solve_in_order(rig: Rig, poses: np.ndarray, limb: tuple, targets: np.ndarray, flat: bool = True) -> np.ndarray:
    """:func:`solve_limb` one frame at a time: frame i starts from frame i−1's solved IK angles plus the change
    of the given poses between the two, so the leg stays on one IK branch (solved from each blended pose alone,
    a lion's stifle flipped 160° between two frames of a sit)."""
    out = np.array(poses, dtype=np.float64)
    dofs = [(limb[0], 0), (limb[0], 1), (limb[1], 1)]
    for i in range(len(out)):
        seed = out[i].copy()
        if i:
            for j, ax in dofs:
                seed[j, ax] = out[i - 1, j, ax] + poses[i, j, ax] - poses[i - 1, j, ax]
        solved = solve_limb(rig, seed[None], limb, targets[i:i + 1], flat=flat)[0]
        if i:
            # an out-of-reach target drives a joint to its limit in one frame (a cat's stifle 1.5 → 2.5 rad):
            # the IK angles move at most MAX_IK_STEP from the seed, and the paw catches up over the next frames
            for j, ax in dofs:
                solved[j, ax] = np.clip(solved[j, ax], seed[j, ax] - MAX_IK_STEP, seed[j, ax] + MAX_IK_STEP)
        out[i] = solved
    return out


MAX_IK_STEP = 0.45   # rad per frame (26°)


def _limit_steps(poses: np.ndarray, limb: tuple) -> np.ndarray:
    """The IK angles of ``limb`` in consecutive poses [B,35,3] moved at most MAX_IK_STEP per frame (in order)."""
    out = np.array(poses, dtype=np.float64)
    for i in range(1, len(out)):
        for j, ax in ((limb[0], 0), (limb[0], 1), (limb[1], 1)):
            out[i, j, ax] = np.clip(out[i, j, ax], out[i - 1, j, ax] - MAX_IK_STEP, out[i - 1, j, ax] + MAX_IK_STEP)
    return out


def hermite(q0: np.ndarray, v0: np.ndarray, q1: np.ndarray, v1: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Cubic Hermite curve [S,...] from value ``q0`` with slope ``v0`` to ``q1`` with slope ``v1`` (slopes per unit
    of ``s`` ∈ [0,1])."""
    s = np.asarray(s, np.float64).reshape(-1, *([1] * np.ndim(q0)))
    h00, h10 = 2 * s ** 3 - 3 * s ** 2 + 1, s ** 3 - 2 * s ** 2 + s
    h01, h11 = -2 * s ** 3 + 3 * s ** 2, s ** 3 - s ** 2
    return h00 * q0 + h10 * v0 + h01 * q1 + h11 * v1


def pad_bottom(rig: Rig, poses: np.ndarray, limb: tuple) -> np.ndarray:
    """z [B] of the lowest vertex the paw joint of ``limb`` carries (zero root translation), per pose [B,35,3]."""
    from animallift.canon.lbs import skinning_transforms_np

    vs = np.flatnonzero(np.argmax(rig.weights, axis=1) == limb[3])
    if not len(vs):
        return _paw_world(rig, poses, limb)[0][:, 2]
    a = skinning_transforms_np(rig.joints, poses)[..., 2, :]                       # [B,35,4] z rows only
    blended = np.einsum("nj,bjc->bnc", rig.weights[vs].astype(np.float64), a)
    return (np.einsum("bnc,nc->bn", blended[..., :3], rig.vertices[vs]) + blended[..., 3]).min(axis=1)


LIFT_POWER = 1.0
ENVELOPE_SLOPE = 0.25    # how fast (per frame) the extra swing flexion may grow or shrink, × BEND in radians
BEND = (0.8, 0.2)        # the extra flexion's share on the middle joint (elbow / stifle) and the lower one (carpus /
                         # hock): elbow-led, as a flexing carpus first dips the toes (0.5/0.5 turned carpi 52° a frame)
MAX_SLOPE = 0.25   # rad per frame: the stance's angular speed a swing starts or ends with is capped at this


def _follow_swings(rig: Rig, poses: np.ndarray, free: np.ndarray, trans: np.ndarray, runs: list, limb: tuple,
                   pad: float, loop: bool, t_n: int, shift: np.ndarray, clearance: float) -> np.ndarray:
    """The swing of ``limb`` between each contact and the next (a loop's last contact leads to its first one a
    pass later) as a cubic Hermite curve in joint angles from the lift-off pose to the touch-down pose, with the
    slopes the stance has there (capped at :data:`MAX_SLOPE`): the angles are C¹ across lift-off and touch-down
    (the paw leaves and lands moving with the ground, no joint changes speed in one frame), plus the free gait's
    swing flexion of the two lower joints. The pad is then kept ``clearance`` × sin(π s) above the ground by
    extra flexion of those joints (:data:`BEND`), the least per frame that clears, under a rate-limited envelope
    (:data:`ENVELOPE_SLOPE`). Joint-space curves instead of per-frame IK toward a world path: IK from a nearly
    straight leg at lift-off picked the hyper-extended branch (elbow 0.04 → 0.30, then a 49° jump)."""
    out = poses.copy()
    joints = list(limb)
    pairs = list(zip(runs[:-1], runs[1:]))
    if loop:
        pairs.append((runs[-1], runs[0] + t_n))
    front = limb[0] in (LIMBS[0][0], LIMBS[1][0])
    bend = np.array([-BEND[0], BEND[1]]) if front else np.array([BEND[0], -BEND[1]])   # (middle, lower) flexion
    for run_a, run_b in pairs:
        a, b = int(run_a[-1]), int(run_b[0])
        swing = np.arange(a + 1, b)                                          # unwrapped frame indices
        if not len(swing):
            continue
        n = float(b - a)
        s = (swing - a) / n
        qa, qb = out[a % t_n, joints], out[b % t_n, joints]
        va = (qa - out[(a - 1) % t_n, joints]) if len(run_a) > 1 else np.zeros_like(qa)
        vb = (out[(b + 1) % t_n, joints] - qb) if len(run_b) > 1 else np.zeros_like(qb)
        va, vb = np.clip(va, -MAX_SLOPE, MAX_SLOPE) * n, np.clip(vb, -MAX_SLOPE, MAX_SLOPE) * n
        curve = hermite(qa, va, qb, vb, s)                                   # [S,4,3]
        fa, fb = free[a % t_n, joints], free[b % t_n, joints]
        lift = free[swing % t_n][:, joints] - (fa[None] + (fb - fa)[None] * s[:, None, None])
        curve[:, 1:3, 1] += lift[:, 1:3, 1]
        frames = swing % t_n
        out[frames[:, None], np.array(joints)[None]] = curve
        if clearance <= 0:
            continue
        need = clearance * np.sin(np.pi * s) ** LIFT_POWER - trans[frames, 2]              # pad bottom, root-relative
        amount = np.zeros(len(swing))
        # the least extra flexion per frame that clears: the first of a grid (a flexing carpus first dips the toes,
        # so the pad's height is not monotonic in it)
        grid = np.linspace(0.0, 2.0, 41)
        trial = np.repeat(out[frames][:, None], len(grid), axis=1)                # [S,G,35,3]
        trial[:, :, limb[1], 1] += bend[0] * grid[None]
        trial[:, :, limb[2], 1] += bend[1] * grid[None]
        trial = clamp(trial.reshape(-1, *out.shape[1:])).astype(np.float64)
        clear = pad_bottom(rig, trial, limb).reshape(len(frames), len(grid)) >= need[:, None]
        amount = np.where(clear.any(axis=1), grid[np.argmax(clear, axis=1)], grid[-1])
        if amount.any():
            # the least flexion profile over every frame's need whose change per frame is at most ENVELOPE_SLOPE
            # (a tent around each need, from 0 at lift-off and touch-down): smooth, and no taller than needed
            pos = np.arange(1, len(swing) + 1, dtype=np.float64)
            env = np.max(amount[None] - ENVELOPE_SLOPE * np.abs(pos[:, None] - pos[None]), axis=1)
            env = np.maximum(env, 0.0)
            out[frames, limb[1], 1] += bend[0] * env
            out[frames, limb[2], 1] += bend[1] * env
    return out


def _smooth_swing(poses: np.ndarray, runs: list, joints: list, t_n: int, loop: bool, passes: int = 6) -> np.ndarray:
    """Diffuse the limb's joint angles over its swing frames with the planted frames held (a [¼, ½, ¼] filter,
    ``passes`` times): the change from the locked stance into the lifted swing is spread over several frames
    instead of one (the per-frame joint turn stays small)."""
    held = np.zeros(t_n, bool)
    for run in runs:
        held[run % t_n] = True
    free = ~held
    if not free.any() or held.all():
        return poses
    out = poses.copy()
    sub = out[:, joints]
    for _ in range(passes):
        prev = np.roll(sub, 1, axis=0) if loop else np.concatenate([sub[:1], sub[:-1]])
        nxt = np.roll(sub, -1, axis=0) if loop else np.concatenate([sub[1:], sub[-1:]])
        sub = np.where(free[:, None, None], 0.25 * prev + 0.5 * sub + 0.25 * nxt, sub)
    out[:, joints] = sub
    return out


def _clear_swing(rig: Rig, poses: np.ndarray, trans: np.ndarray, runs: list, k: int, limb: tuple, pad: float, loop: bool,
                 t_n: int, clearance: float, power: float = 0.5) -> np.ndarray:
    """Lift paw ``k``'s swing frames that would skim the ground: the pad's height is kept at least
    ``clearance`` × sin(π s)^power (s: 0 at lift-off, 1 at touch-down) by flexing the limb (IK toward the same
    x, higher z). The profile rises fast after lift-off and falls just before touch-down, and is 0 at both ends."""
    planted = np.zeros(t_n, bool)
    for run in runs:
        planted[run % t_n] = True
    swing = np.flatnonzero(~planted)
    if not len(swing) or clearance <= 0:
        return poses
    # s per swing frame: position inside its swing run (cyclic runs of ~planted)
    s = np.zeros(t_n)
    for run in contact_runs(~planted, loop=loop):
        s[run % t_n] = (np.arange(len(run)) + 1.0) / (len(run) + 1.0)
    paw, _ = _paw_world(rig, poses[swing], limb)
    need = pad + clearance * np.sin(np.pi * s[swing]) ** power - trans[swing, 2]
    low = paw[:, 2] < need
    if not low.any():
        return poses
    frames = swing[low]
    targets = paw[low].copy()
    targets[:, 2] = need[low]
    solved = solve_limb(rig, poses[frames], limb, targets, flat=False)
    out = poses.copy()
    out[frames] = solved
    return out
