"""Layer 2 of ik_core: the POE chain, D–H conversion, URDF loading."""

from .chain import AxisRelation, Chain, closest_points_of_lines
from .dh import (
    chain_from_dh,
    dh_modified_transform,
    dh_standard_transform,
    standard_dh_from_chain,
    StandardDH,
)
from .skeleton import Skeleton, skeleton

__all__ = [
    'AxisRelation',
    'Chain',
    'Skeleton',
    'StandardDH',
    'chain_from_dh',
    'closest_points_of_lines',
    'dh_modified_transform',
    'dh_standard_transform',
    'skeleton',
    'standard_dh_from_chain',
]
