"""A three-joint test arm in MJCF (a turret, an upper and a lower link, a ``tip`` site), for the
tests of bodies from files: each part that a test varies is a parameter."""

from __future__ import annotations

from pathlib import Path

ARM_XML = """<mujoco>{assets}
  <worldbody>{world}
    <body name="turret" pos="0 0 0.05">
      <joint name="j1" {j1}/>
      <geom {geom}/>
      <body name="upper" pos="0 0 0.03">
        <joint name="j2" axis="-1 0 0" range="-90 120"/>
        <geom type="capsule" fromto="0 0 0 0 0 {l2}" size="0.02"/>
        <body name="lower" pos="0 0 {l2}">
          <joint name="j3" axis="-1 0 0" range="-150 150"/>
          <geom type="capsule" fromto="0 0 0 0 0 {l3}" size="0.02"/>
          <site name="tip" pos="0 0 {l3}"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>"""


def write_arm(path: Path, *, assets: str = "", world: str = "", j1: str = 'axis="0 0 1" range="-170 170"',
              geom: str = 'type="cylinder" fromto="0 0 0 0 0 0.03" size="0.03"', l2: str = "0.25",
              l3: str = "0.25") -> Path:
    """Write the arm (link lengths ``l2``, ``l3`` in m) to ``path``; returns ``path``."""
    path.write_text(ARM_XML.format(assets=assets, world=world, j1=j1, geom=geom, l2=l2, l3=l3))
    return path
