#!/usr/bin/env bash
# The corpus's files by tools other than Blender (issue 19, item 2), made from the project's own
# characters (assets/characters/, MIT) by each tool's own exporter, unchanged afterwards:
#   assimp52_collada/tall.dae         Assimp 5.2 COLLADA exporter        (assimp export -fcollada -jiv)
#   assimp52_gltf/child.glb           Assimp 5.2 glTF 2.0 binary exporter (assimp export -fglb2)
#   fbx2gltf097_glb/adult.glb         Blender 4.5 FBX exporter, then FBX2glTF 0.9.7 (Autodesk FBX SDK)
#   gltf_pipeline431_embedded/tall.gltf  ... FBX2glTF, then Cesium's gltf-pipeline 4.3.1 (base64 data URIs)
#   gltf_transform451_quantized/child.glb  glTF-Transform 4.5.1 quantize (KHR_mesh_quantization) of
#                                     blender45_gltf/child.glb
#   three187_gltf/child.glb           three.js r187 ColladaLoader, then its GLTFExporter
#   babylon928_glb/child.glb          Babylon.js 9.28 glTF loader, then its glTF serializer, of
#                                     blender45_gltf/child.glb
# Needs: assimp (Debian's assimp-utils), node and npm (the npm packages go to a temporary folder),
# .venv-bpy (scripts/interop.sh makes it) for the FBX step. Each folder's SOURCE.txt says the rest.
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
REPO=$(cd "$HERE/../.." && pwd)
CHARS=$REPO/assets/characters
BPY=${GAIT_BLENDER_PYTHON:-$REPO/.venv-bpy/bin/python}
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT

(cd "$WORK" && npm init -y >/dev/null && npm install --no-audit --no-fund --silent \
  @gltf-transform/cli@4.5.1 gltf-pipeline@4.3.1 fbx2gltf@0.9.7 three@0.187.0 @xmldom/xmldom@0.8 \
  @babylonjs/core@9.28.0 @babylonjs/loaders@9.28.0 @babylonjs/serializers@9.28.0)
FBX2GLTF=$WORK/node_modules/fbx2gltf/bin/Linux/FBX2glTF
chmod +x "$FBX2GLTF"

mkdir -p "$HERE"/{assimp52_collada,assimp52_gltf,fbx2gltf097_glb,gltf_pipeline431_embedded,gltf_transform451_quantized,three187_gltf,babylon928_glb}
assimp export "$CHARS/tall.dae" "$HERE/assimp52_collada/tall.dae" -fcollada -jiv
cp "$CHARS/tall_D.png" "$HERE/assimp52_collada/"
assimp export "$CHARS/child.dae" "$HERE/assimp52_gltf/child.glb" -fglb2
cp "$CHARS/child_D.png" "$HERE/assimp52_gltf/"

for who in adult tall; do
  "$BPY" "$HERE/make_blender_exports.py" --fbx "$who" "$WORK/$who.fbx"
  "$FBX2GLTF" --binary --input "$WORK/$who.fbx" --output "$WORK/$who"
done
cp "$WORK/adult.glb" "$HERE/fbx2gltf097_glb/adult.glb"
"$WORK/node_modules/.bin/gltf-pipeline" -i "$WORK/tall.glb" -o "$HERE/gltf_pipeline431_embedded/tall.gltf"

"$WORK/node_modules/.bin/gltf-transform" quantize "$HERE/blender45_gltf/child.glb" \
  "$HERE/gltf_transform451_quantized/child.glb"
cp "$HERE/three_export.mjs" "$HERE/babylon_export.mjs" "$WORK/"
(cd "$WORK" && node three_export.mjs "$CHARS/child.dae" "$HERE/three187_gltf/child.glb")
(cd "$WORK" && node babylon_export.mjs "$HERE/blender45_gltf/child.glb" "$HERE/babylon928_glb/child.glb")
sha256sum "$HERE"/*/*.{dae,glb,gltf}
