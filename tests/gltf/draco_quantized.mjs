// Writes a GLB whose one primitive is KHR_draco_mesh_compression over
// KHR_mesh_quantization data, as `gltf-transform quantize` then `draco`
// make it: POSITION normalized SHORT, NORMAL normalized BYTE, the node's
// scale and translation undoing the quantization.  glTF-Transform's own
// Draco writer (draco3dgltf) encodes the integer attributes as they are.
// Nothing of quatrot is used here.
//
// usage: node draco_quantized.mjs OUT.glb

import { Document, NodeIO } from '@gltf-transform/core';
import { KHRDracoMeshCompression, KHRMeshQuantization } from '@gltf-transform/extensions';
import draco3d from 'draco3dgltf';

const out = process.argv[2];
if (!out) {
	console.error('usage: node draco_quantized.mjs OUT.glb');
	process.exit(2);
}

// A 5 x 5 grid on a curved sheet spanning the cube [-1, 1]^3: corners
// near (+-1, +-1, +-1), so that a general rotation takes codes out of
// the SHORT range (quatrot must then widen), and a quarter-turn moves
// codes exactly.
const n = 5;
const pos = [];
const nrm = [];
for (let j = 0; j < n; j++) {
	for (let i = 0; i < n; i++) {
		const x = -1 + (2 * i) / (n - 1);
		const y = -1 + (2 * j) / (n - 1);
		const z = 0.95 * x * y;
		pos.push(x * 0.98, y * 0.98, z);
		const l = Math.hypot(0.95 * y, 0.95 * x, 1);
		nrm.push(-0.95 * y / l, -0.95 * x / l, 1 / l);
	}
}
const idx = [];
for (let j = 0; j < n - 1; j++) {
	for (let i = 0; i < n - 1; i++) {
		const a = j * n + i;
		idx.push(a, a + 1, a + n, a + 1, a + n + 1, a + n);
	}
}
const q16 = Int16Array.from(pos, (v) => Math.round(v * 32767));
const q8 = Int8Array.from(nrm, (v) => Math.round(v * 127));

const doc = new Document();
doc.createExtension(KHRMeshQuantization).setRequired(true);
doc.createExtension(KHRDracoMeshCompression).setRequired(true)
	.setEncoderOptions({ method: KHRDracoMeshCompression.EncoderMethod.EDGEBREAKER });
const buffer = doc.createBuffer();
const position = doc.createAccessor().setType('VEC3').setArray(q16)
	.setNormalized(true).setBuffer(buffer);
const normal = doc.createAccessor().setType('VEC3').setArray(q8)
	.setNormalized(true).setBuffer(buffer);
const indices = doc.createAccessor().setType('SCALAR')
	.setArray(Uint16Array.from(idx)).setBuffer(buffer);
const prim = doc.createPrimitive().setAttribute('POSITION', position)
	.setAttribute('NORMAL', normal).setIndices(indices);
const mesh = doc.createMesh().addPrimitive(prim);
const node = doc.createNode().setMesh(mesh).setScale([2.5, 2.5, 2.5])
	.setTranslation([0.5, -1, 2]);
doc.createScene().addChild(node);
doc.getRoot().setDefaultScene(doc.getRoot().listScenes()[0]);

const io = new NodeIO()
	.registerExtensions([KHRDracoMeshCompression, KHRMeshQuantization])
	.registerDependencies({
		'draco3d.encoder': await draco3d.createEncoderModule(),
		'draco3d.decoder': await draco3d.createDecoderModule(),
	});
await io.write(out, doc);
