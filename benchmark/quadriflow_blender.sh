#!/bin/bash
# QuadriFlow (Huang et al. 2018) through Debian's Blender, which bundles it as
# the "Quad" voxel-free remesher, with QuadriFlow's own command line:
#   benchmark/quadriflow_blender.sh -i IN.obj -o OUT.obj -f FACES
# so that the experiments driver can use it as a peer:
#   QUADRIFLOW=benchmark/quadriflow_blender.sh benchmark/run_experiments.sh ...
# Needs `apt-get install blender`. Coordinates are kept as they are (no axis
# conversion on import or export). The remesh alone (without Blender's start-up
# and file input/output) takes the seconds written to OUT.obj.seconds.
set -euo pipefail
in= out= faces=
while [ $# -gt 0 ]; do
  case "$1" in
    -i) in=$2; shift 2 ;;
    -o) out=$2; shift 2 ;;
    -f) faces=$2; shift 2 ;;
    *) echo "quadriflow_blender.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
[ -n "$in" ] && [ -n "$out" ] && [ -n "$faces" ] || { echo "usage: $0 -i IN.obj -o OUT.obj -f FACES" >&2; exit 2; }
command -v blender >/dev/null || { echo "quadriflow_blender.sh: blender not installed (apt-get install blender)" >&2; exit 2; }
blender -b --factory-startup --python-exit-code 1 --python-expr "
import bpy, sys, time
bpy.ops.object.select_all(action='SELECT'); bpy.ops.object.delete()
bpy.ops.wm.obj_import(filepath='$in', forward_axis='Y', up_axis='Z')
obj = bpy.context.selected_objects[0]
bpy.context.view_layer.objects.active = obj
t0 = time.perf_counter()
r = bpy.ops.object.quadriflow_remesh(target_faces=$faces, mode='FACES', seed=0, use_mesh_symmetry=False,
                                     use_preserve_sharp=False, use_preserve_boundary=True, smooth_normals=False)
if 'FINISHED' not in r: sys.exit('quadriflow_remesh: ' + str(r))
open('$out.seconds', 'w').write('%.6f\\n' % (time.perf_counter() - t0))
bpy.ops.wm.obj_export(filepath='$out', export_selected_objects=True, forward_axis='Y', up_axis='Z',
                      export_materials=False, export_uv=False, export_normals=False, apply_modifiers=False)
"
[ -s "$out" ] || { echo "quadriflow_blender.sh: no output $out" >&2; exit 1; }
