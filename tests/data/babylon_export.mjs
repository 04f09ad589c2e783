// Babylon.js as an exporter (issue 19's corpus): loads a .glb into a Babylon scene (NullEngine, no
// GPU) with Babylon's glTF loader and writes the scene with Babylon's glTF serializer as a .glb, as a
// Babylon.js user's tool would. Run by make_tool_exports.sh under Node with @babylonjs/core, loaders
// and serializers:  node babylon_export.mjs IN.glb OUT.glb
import fs from 'node:fs';
import { NullEngine, Scene, SceneLoader } from '@babylonjs/core';
import '@babylonjs/loaders/glTF/index.js';
import { GLTF2Export } from '@babylonjs/serializers/glTF/index.js';

const [input, output] = process.argv.slice(2);
const engine = new NullEngine();
const scene = new Scene(engine);
const url = 'data:model/gltf-binary;base64,' + fs.readFileSync(input).toString('base64');
await SceneLoader.AppendAsync('', url, scene, undefined, '.glb');
const exported = await GLTF2Export.GLBAsync(scene, 'model');
fs.writeFileSync(output, Buffer.from(await exported.files['model.glb'].arrayBuffer()));
console.log(`Babylon.js glTF serializer wrote ${output}`);
