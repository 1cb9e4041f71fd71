"""
The hostile URDF corpus (test/data/hostile_urdf): each file and what loading it gives.

``REFUSED``: ``{file: words of its one-line refusal}``; ``LOADED``: the files that load (their
checks are in test_urdf_hostile.py).  The API, CLI and node tests all take their cases from
here, so a new file is covered by all three once it is listed.
"""

from pathlib import Path

HOSTILE = Path(__file__).resolve().parents[1] / 'data' / 'hostile_urdf'
# no message is longer: a refusal names the element at fault, never the whole file
MAX_MESSAGE_CHARS = 400

REFUSED = {
    'underscore_number.urdf': 'joint \'j2\': <origin xyz="1_0 0 0.5"> must be 3 numbers',
    'arabic_indic_digits.urdf': 'joint \'j2\': <origin xyz="\u0661 0 0"> must be 3 numbers',
    'hex_number.urdf': 'joint \'j2\': <origin xyz="0x1p0 0 0"> must be 3 numbers',
    'nan_rpy.urdf': 'joint \'j2\': <origin rpy="0 nan 0"> must be 3 numbers',
    'inf_limits.urdf': 'joint \'j1\': <limit lower="inf"> is not a number',
    'overflowing_number.urdf': 'joint \'j2\': <origin xyz="1e400 0 0"> is out of range',
    'huge_origin.urdf': 'joint \'j2\': <origin xyz="1e300 0 0"> is beyond ±1e+06 m',
    'limits_1e308.urdf': "joint 'j1' has limits lower=-1e+308 upper=1e+308 beyond ±1000 rad",
    'limits_1e4.urdf': "joint 'j1' has limits lower=-10000 upper=10000 beyond ±1000 rad",
    'repeated_joint_names.urdf': "joint names repeated: ['j']",
    'repeated_link_names.urdf': "link names repeated: ['l1']",
    'truncated.urdf': 'not well-formed XML',
    'entity_expansion.urdf': 'not well-formed XML',
    'joint_without_parent.urdf': 'joint \'j3\' has no <parent link="...">',
    'two_parents.urdf': "link 'tool0' has two parent joints ('j2' and 'j3')",
    'unknown_type_in_chain.urdf': "joint 'j2' has unknown type 'spherical'",
    'newline_in_name.urdf': "joint 'j2\\n[ERROR] forged line' is prismatic",
    'long_name.urdf': "joint '" + 'j' * 64 + "…(20000 chars)' is prismatic",
}
LOADED = (
    'axis_1e200.urdf',
    'byte_order_mark.urdf',
    'latin1_declared.urdf',
    'external_entity.urdf',
)
