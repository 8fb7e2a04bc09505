"""The avatar: body model (URDF package data), kinematics, hands, orientation, sign space."""
