// validate.mjs FILE.glb... — the Khronos glTF-Validator (npm gltf-validator) on each file: prints one line per file
// (errors, warnings, infos, and the messages of the errors and warnings) and exits 1 if any file has an error or cannot
// be read, 2 without arguments.
import { readFileSync } from 'node:fs';
import { basename } from 'node:path';
import validator from 'gltf-validator';

const files = process.argv.slice(2);
if (files.length === 0) { console.error('usage: node validate.mjs FILE.glb...'); process.exit(2); }
let failed = 0;
for (const file of files) {
  let report;
  try {
    report = await validator.validateBytes(new Uint8Array(readFileSync(file)), { uri: basename(file), maxIssues: 0 });
  } catch (e) {
    console.log(`FAIL ${file}: ${e && e.message ? e.message : e}`);
    failed++;
    continue;
  }
  const i = report.issues;
  const info = report.info || {};
  console.log(`${i.numErrors ? 'FAIL' : 'ok  '} ${file}: glTF-Validator ${report.validatorVersion}: ${i.numErrors} errors, ` +
              `${i.numWarnings} warnings, ${i.numInfos} infos (${info.animationCount ?? 0} animations, ` +
              `${info.totalVertexCount ?? 0} vertices, ${info.totalTriangleCount ?? 0} triangles)`);
  for (const m of i.messages) if (m.severity <= 1) console.log(`     ${m.severity === 0 ? 'error' : 'warning'} ${m.code} at ${m.pointer ?? ''}: ${m.message}`);
  if (i.numErrors > 0) failed++;
}
process.exit(failed ? 1 : 0);
