// three.js as an exporter (issue 19's corpus): reads a COLLADA file with three.js's ColladaLoader and
// writes what it built with three.js's GLTFExporter as a binary .glb, as a three.js user's tool would.
// Run by make_tool_exports.sh under Node with the three and @xmldom/xmldom packages:
//   node three_export.mjs IN.dae OUT.glb
// Node has no DOM: @xmldom/xmldom stands in for DOMParser, a small FileReader for the exporter's
// Blob reading, and no image is decoded (materials keep their colours, not their textures).
import fs from 'node:fs';
import path from 'node:path';
import { DOMParser } from '@xmldom/xmldom';
import * as THREE from 'three';
import { ColladaLoader } from 'three/examples/jsm/loaders/ColladaLoader.js';
import { GLTFExporter } from 'three/examples/jsm/exporters/GLTFExporter.js';
import { mergeVertices } from 'three/examples/jsm/utils/BufferGeometryUtils.js';

globalThis.DOMParser = DOMParser;
THREE.TextureLoader.prototype.load = function () { return new THREE.Texture(); };
globalThis.FileReader = class {
  readAsArrayBuffer(blob) { blob.arrayBuffer().then((b) => { this.result = b; this.onloadend(); }); }
  readAsDataURL(blob) {
    blob.arrayBuffer().then((b) => {
      this.result = 'data:' + blob.type + ';base64,' + Buffer.from(b).toString('base64');
      this.onloadend();
    });
  }
};

const [input, output] = process.argv.slice(2);
const collada = new ColladaLoader().parse(fs.readFileSync(input, 'utf8'), path.dirname(input) + '/');
collada.scene.traverse((o) => {
  if (o.material) (Array.isArray(o.material) ? o.material : [o.material]).forEach((m) => { m.map = null; });
  if (o.isSkinnedMesh) o.geometry = mergeVertices(o.geometry);  // ColladaLoader gives every triangle its own vertices
});
new GLTFExporter().parse(collada.scene, (glb) => {
  fs.writeFileSync(output, Buffer.from(glb));
  console.log(`three.js r${THREE.REVISION} GLTFExporter wrote ${output} (${glb.byteLength} bytes)`);
}, (err) => { console.error(err); process.exit(1); }, { binary: true });
