// Validates a .glb with the Khronos glTF validator and prints, one fact per line, what the
// C++ test compares against its inputs:
//   numErrors N / numWarnings N / issue <severity> <code> <pointer> <message>
//   joint <i> <name> <tx> <ty> <tz>        (skin joint nodes, rest translation)
//   ibm <i> <m12> <m13> <m14>              (inverse bind matrix translation)
//   mesh <vertices> <indices> <targets...> (counts and morph target names)
//   position <i> <x> <y> <z>               (first vertices)
//   keys <count> <last time>
//   rotation <node> <frame> <x> <y> <z> <w>
//   translation <node> <frame> <x> <y> <z>
//   weights <frame> <w...>
// Usage: node validate_glb.js FILE.glb  (T2MX_SOURCE_DIR locates the validator package).
'use strict';
const fs = require('fs');
const path = require('path');

const root = process.env.T2MX_SOURCE_DIR || path.join(__dirname, '..', '..');
const validator = require(path.resolve(root, '.tools', 'node_modules', 'gltf-validator'));
const bytes = new Uint8Array(fs.readFileSync(process.argv[2]));

function parseGlb(data) {
  const view = new DataView(data.buffer, data.byteOffset, data.byteLength);
  const jsonLength = view.getUint32(12, true);
  const json = JSON.parse(Buffer.from(data.subarray(20, 20 + jsonLength)).toString('utf8'));
  const binStart = 20 + jsonLength + 8;
  return {json, bin: data.subarray(binStart)};
}

function readAccessor(glb, index) {
  const accessor = glb.json.accessors[index];
  const bufferView = glb.json.bufferViews[accessor.bufferView];
  const components = {SCALAR: 1, VEC3: 3, VEC4: 4, MAT4: 16}[accessor.type];
  const offset = (bufferView.byteOffset || 0) + (accessor.byteOffset || 0);
  const n = accessor.count * components;
  const slice = glb.bin.slice(offset, offset + bufferView.byteLength);
  const buffer = slice.buffer.slice(slice.byteOffset, slice.byteOffset + slice.byteLength);
  let values;
  if (accessor.componentType === 5126) values = new Float32Array(buffer, 0, n);
  else if (accessor.componentType === 5123) values = new Uint16Array(buffer, 0, n);
  else values = new Uint32Array(buffer, 0, n);
  return {values, components, count: accessor.count};
}

validator.validateBytes(bytes, {maxIssues: 50}).then((report) => {
  console.log('numErrors ' + report.issues.numErrors);
  console.log('numWarnings ' + report.issues.numWarnings);
  for (const m of report.issues.messages) {
    console.log(['issue', m.severity, m.code, m.pointer, m.message].join(' '));
  }
  const glb = parseGlb(bytes);
  const json = glb.json;
  if (json.skins && json.skins.length > 0) {
    const skin = json.skins[0];
    const ibm = readAccessor(glb, skin.inverseBindMatrices).values;
    skin.joints.forEach((node, i) => {
      const t = json.nodes[node].translation || [0, 0, 0];
      console.log(['joint', i, json.nodes[node].name, t[0], t[1], t[2]].join(' '));
      console.log(['ibm', i, ibm[16 * i + 12], ibm[16 * i + 13], ibm[16 * i + 14]].join(' '));
    });
  } else {
    json.nodes.forEach((node, i) => {
      const t = node.translation || [0, 0, 0];
      console.log(['joint', i, node.name, t[0], t[1], t[2]].join(' '));
    });
  }
  if (json.meshes && json.meshes.length > 0) {
    const mesh = json.meshes[0];
    const primitive = mesh.primitives[0];
    const positions = readAccessor(glb, primitive.attributes.POSITION);
    const indices = json.accessors[primitive.indices].count;
    const names = (mesh.extras && mesh.extras.targetNames) || [];
    console.log(['mesh', positions.count, indices, (primitive.targets || []).length].concat(names).join(' '));
    for (let i = 0; i < Math.min(positions.count, 4); ++i) {
      console.log(['position', i, positions.values[3 * i], positions.values[3 * i + 1],
                   positions.values[3 * i + 2]].join(' '));
    }
  }
  const animation = json.animations[0];
  let printedKeys = false;
  for (const channel of animation.channels) {
    const sampler = animation.samplers[channel.sampler];
    const input = readAccessor(glb, sampler.input);
    if (!printedKeys) {
      console.log(['keys', input.count, input.values[input.count - 1]].join(' '));
      printedKeys = true;
    }
    const output = readAccessor(glb, sampler.output);
    const per = output.values.length / input.count;
    for (let f = 0; f < input.count; ++f) {
      const v = Array.from(output.values.slice(f * per, (f + 1) * per));
      if (channel.target.path === 'weights') console.log(['weights', f].concat(v).join(' '));
      else console.log([channel.target.path, channel.target.node, f].concat(v).join(' '));
    }
  }
}).catch((error) => {
  console.log('exception ' + error);
  process.exit(3);
});
