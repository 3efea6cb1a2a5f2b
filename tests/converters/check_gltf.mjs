// Checks an exported glTF with real clients: the Khronos validator and three.js's
// GLTFLoader. Usage: node check_gltf.mjs FILE [expected_targets] [expected_channels]
// Prints a JSON summary; exits 1 if the validator reports any error or warning, or the
// counts differ from the expected ones.
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';

const require = createRequire(process.env.FAPKIT_NODE_MODULES + '/');
const validator = require('gltf-validator');
const file = process.argv[2];
const wantTargets = process.argv[3] === undefined ? -1 : Number(process.argv[3]);
const wantChannels = process.argv[4] === undefined ? -1 : Number(process.argv[4]);
const bytes = new Uint8Array(fs.readFileSync(file));

const report = await validator.validateBytes(bytes, {
  uri: path.basename(file),
  externalResourceFunction: (uri) => Promise.reject(new Error('no external resources: ' + uri)),
});
const issues = report.issues;

// three.js in plain node: GLTFLoader.parse on the bytes (textures are skipped: no DOM).
globalThis.self = globalThis;
globalThis.ProgressEvent ??= class extends Event {
  constructor(type, init = {}) { super(type); Object.assign(this, init); }
};
const three = await import(process.env.FAPKIT_NODE_MODULES + '/three/build/three.module.js');
const { GLTFLoader } = await import(process.env.FAPKIT_NODE_MODULES + '/three/examples/jsm/loaders/GLTFLoader.js');
const loader = new GLTFLoader();
loader.register(() => ({ name: 'skip-textures', loadTexture: () => Promise.resolve(new three.Texture()) }));
const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
const gltf = await new Promise((resolve, reject) => loader.parse(buffer, '', resolve, reject));
let targets = 0, names = [];
gltf.scene.traverse((o) => {
  if (o.isMesh && o.morphTargetInfluences) {
    targets = o.morphTargetInfluences.length;
    names = Object.keys(o.morphTargetDictionary || {});
  }
});
const channels = gltf.animations.reduce((n, a) => n + a.tracks.length, 0);
const summary = {
  errors: issues.numErrors, warnings: issues.numWarnings, infos: issues.numInfos,
  messages: issues.messages.filter((m) => m.severity <= 1).map((m) => `${m.code}: ${m.message} (${m.pointer})`),
  three_targets: targets, three_target_names: names.length, three_channels: channels,
};
console.log(JSON.stringify(summary));
const ok = issues.numErrors === 0 && issues.numWarnings === 0 &&
  (wantTargets < 0 || (targets === wantTargets && names.length === wantTargets)) &&
  (wantChannels < 0 || channels === wantChannels);
process.exit(ok ? 0 : 1);
