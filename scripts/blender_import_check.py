"""Imports a BVH into Blender headless and checks its frames and bones.

    blender -b --factory-startup --python-exit-code 1 \
        --python scripts/blender_import_check.py -- FILE.bvh [--frames N] [--bones N]

Prints one line `BLENDER-CHECK ...` with what Blender made of the file: the number of
bones of the imported armature, the number of keyframes on its curves, the action's
frame range and the scene frame rate taken from the file's Frame Time. With --frames
or --bones it asserts them (a failed check exits 1).
"""

import argparse
import builtins
import sys

import bpy

# Debian's Blender 3.4 BVH importer opens files with mode 'rU', which Python 3.11
# refuses: drop the 'U' before it reaches the real open.
_real_open = builtins.open


def _open_without_u(file, mode="r", *args, **kwargs):
    if isinstance(mode, str) and "U" in mode:
        mode = mode.replace("U", "") or "r"
    return _real_open(file, mode, *args, **kwargs)


builtins.open = _open_without_u

argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
parser = argparse.ArgumentParser(prog="blender_import_check.py")
parser.add_argument("bvh")
parser.add_argument("--frames", type=int)
parser.add_argument("--bones", type=int)
args = parser.parse_args(argv)

bpy.ops.wm.read_factory_settings(use_empty=True)
result = bpy.ops.import_anim.bvh(
    filepath=args.bvh, update_scene_fps=True, update_scene_duration=True
)
assert result == {"FINISHED"}, f"import failed: {result}"

scene = bpy.context.scene
armatures = [o for o in scene.objects if o.type == "ARMATURE"]
assert len(armatures) == 1, f"expected one armature, found {len(armatures)}"
armature = armatures[0]
bones = len(armature.data.bones)
action = armature.animation_data.action
keyframes = max(len(curve.keyframe_points) for curve in action.fcurves)
start, end = action.frame_range
fps = scene.render.fps / scene.render.fps_base

# Where the first bone's head is at the first and last frames (Blender is Z-up: the
# importer maps BVH (x, y, z) to (x, -z, y)).
root_bone = armature.pose.bones[0]
scene.frame_set(int(start))
first = armature.matrix_world @ root_bone.head
scene.frame_set(int(end))
last = armature.matrix_world @ root_bone.head

print(
    f"BLENDER-CHECK file={args.bvh} bones={bones} frames={keyframes} "
    f"frame_range={start:.0f}-{end:.0f} scene_fps={fps:.3f} "
    f"root_bone={root_bone.name} head_first=({first.x:.3f}, {first.y:.3f}, {first.z:.3f}) "
    f"head_last=({last.x:.3f}, {last.y:.3f}, {last.z:.3f})"
)
if args.frames is not None:
    assert keyframes == args.frames, f"expected {args.frames} frames, Blender has {keyframes}"
if args.bones is not None:
    assert bones == args.bones, f"expected {args.bones} bones, Blender has {bones}"
print("BLENDER-CHECK ok")
