"""Lumped-mass discretisation of a multi-component line (thesis 3.2.1, 4.3.2-4.3.4).

Nodes are numbered 0 (anchor) to n_nodes - 1 (fairlead) across all segments; element e joins
nodes e and e + 1 and belongs to one segment. Each node carries half of each adjacent
element (mass, weight in water, added mass, drag area), plus the clump weight or buoy at a
joint. This is the usual lumping (MoorDyn, OrcaFlex); it conserves the line's mass and weight
exactly. The thesis's factor 1.5 on the first lifted node and on node N (and its eq. 4.23 for
"inactive-empty" joints) compensates for its own numbering, in which the end nodes of each
segment are massless; with half-element lumping no such correction is needed
(docs/mooring.md, "Deviations").
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .linefile import LineDefinition

# Columns of MeshArrays.node (per-node properties).
NP_MASS = 0  # structural mass (line share + clump/buoy), kg
NP_AN = 1  # normal added mass of the line share, kg
NP_AT = 2  # tangential added mass of the line share, kg
NP_AISO = 3  # isotropic added mass of a clump/buoy, kg
NP_CDN = 4  # 0.5 * rho * sum(0.5 * Cdn * D * l0): normal drag factor, N/(m/s)^2
NP_CDT = 5  # same with Cdt, tangential
NP_CDISO = 6  # 0.5 * rho * CdA of a clump/buoy, isotropic
NP_WEIGHT = 7  # weight in water (line share + clump/buoy), N (negative: net buoyancy)
NP_INV_MN = 8  # 1 / (mass + A_iso + A_n): inverse normal mass, 1/kg (derived, for speed)
NP_INV_MT = 9  # 1 / (mass + A_iso + A_t): inverse tangential mass
N_NODE_PROPS = 10

# Columns of MeshArrays.elem.
EP_L0 = 0  # unstretched element length, m
EP_EA = 1  # axial stiffness, N
EP_W = 2  # weight in water per unit length, N/m
N_ELEM_PROPS = 3


@dataclass(frozen=True)
class LineMesh:
    """Per-node and per-element property arrays of one line (float64, C order)."""

    node: np.ndarray  # (n_nodes, N_NODE_PROPS)
    elem: np.ndarray  # (n_elements, N_ELEM_PROPS)
    segment_of_element: np.ndarray  # (n_elements,) int, 0-based segment index
    joint_nodes: np.ndarray  # (n_segments - 1,) int: node index of each joint
    arc_length: np.ndarray  # (n_nodes,) unstretched arc length from the anchor, m

    @property
    def n_nodes(self) -> int:
        return self.node.shape[0]

    @property
    def n_elements(self) -> int:
        return self.elem.shape[0]


def build_mesh(line: LineDefinition) -> LineMesh:
    """Discretise ``line`` into lumped masses (see the module docstring)."""
    rho = line.water_density
    ne = line.n_elements
    nn = ne + 1
    node = np.zeros((nn, N_NODE_PROPS))
    elem = np.zeros((ne, N_ELEM_PROPS))
    seg_of = np.zeros(ne, dtype=np.int64)
    joint_nodes = np.zeros(max(len(line.segments) - 1, 0), dtype=np.int64)
    arc = np.zeros(nn)

    e = 0
    for si, seg in enumerate(line.segments):
        l0 = seg.length / seg.elements
        w = seg.weight_in_water(rho)
        an = seg.Can * rho * seg.area * l0
        at = seg.Cat * rho * seg.area * l0
        cdn = 0.5 * rho * seg.Cdn * seg.diameter * l0
        cdt = 0.5 * rho * seg.Cdt * seg.diameter * l0
        for _ in range(seg.elements):
            elem[e] = (l0, seg.EA, w)
            seg_of[e] = si
            for nd in (e, e + 1):
                node[nd, NP_MASS] += 0.5 * seg.mass_per_length * l0
                node[nd, NP_AN] += 0.5 * an
                node[nd, NP_AT] += 0.5 * at
                node[nd, NP_CDN] += 0.5 * cdn
                node[nd, NP_CDT] += 0.5 * cdt
                node[nd, NP_WEIGHT] += 0.5 * w * l0
            arc[e + 1] = arc[e] + l0
            e += 1
        if si < len(line.segments) - 1:
            joint_nodes[si] = e
    for jt in line.joints:
        nd = joint_nodes[jt.after_segment - 1]
        node[nd, NP_MASS] += jt.mass
        node[nd, NP_AISO] += jt.Ca * rho * jt.volume
        node[nd, NP_CDISO] += 0.5 * rho * jt.CdA
        wj = jt.weight_in_water(rho)
        node[nd, NP_WEIGHT] += wj
    m = node[:, NP_MASS] + node[:, NP_AISO]
    node[:, NP_INV_MN] = 1.0 / (m + node[:, NP_AN])
    node[:, NP_INV_MT] = 1.0 / (m + node[:, NP_AT])
    return LineMesh(node=node, elem=elem, segment_of_element=seg_of, joint_nodes=joint_nodes,
                    arc_length=arc)


def anchor_weight_in_water(line: LineDefinition) -> float:
    return line.anchor.weight_in_water(line.water_density)


def total_weight_in_water(line: LineDefinition) -> float:
    """Weight in water of all segments and joints (N), excluding the anchor."""
    rho = line.water_density
    return (sum(s.weight_in_water(rho) * s.length for s in line.segments)
            + sum(j.weight_in_water(rho) for j in line.joints))

