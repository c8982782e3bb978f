// Runs the Khronos glTF validator (npm's gltf-validator) on one file:
//   NODE_PATH=tools/node_modules node tests/fish/validate_gltf.js FILE
// Prints the counts and every message; exits 1 when it finds errors.
const validator = require('gltf-validator');
const fs = require('fs');
const path = process.argv[2];
validator.validateBytes(new Uint8Array(fs.readFileSync(path)), { maxIssues: 100 }).then((r) => {
  const i = r.issues;
  console.log(`${path}: ${i.numErrors} errors, ${i.numWarnings} warnings, ${i.numInfos} infos, ${i.numHints} hints`);
  const severity = ['error', 'warning', 'info', 'hint'];
  for (const m of i.messages) console.log(`  ${severity[m.severity]} ${m.code} ${m.pointer || ''}: ${m.message}`);
  process.exit(i.numErrors > 0 ? 1 : 0);
}, (e) => { console.error(e); process.exit(2); });
