// Every GLB given passes the Khronos glTF validator (npm gltf-validator) with no error and no
// warning. Usage: node validate_glb.mjs FILE.glb...
import fs from 'fs';
import path from 'path';
import { fileURLToPath } from 'url';
import { createRequire } from 'module';

const here = path.dirname(fileURLToPath(import.meta.url));
const require = createRequire(path.join(here, '../../web/package.json'));
const validator = require('gltf-validator');

let bad = 0;
for (const file of process.argv.slice(2)) {
  const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)));
  const i = report.issues;
  const info = report.info || {};  // absent when the file is not readable glTF at all
  const shown = i.messages.filter((m) => m.severity <= 1).slice(0, 5)
    .map((m) => `${m.code} at ${m.pointer}: ${m.message}`);
  const ok = i.numErrors === 0 && i.numWarnings === 0;
  if (!ok) bad++;
  console.log(`${ok ? 'ok' : 'FAIL'} ${file}: ${i.numErrors} errors, ${i.numWarnings} warnings, ` +
              `${i.numInfos} infos, ${info.drawCallCount} draw calls, ` +
              `${info.totalTriangleCount} triangles${shown.length ? '\n  ' + shown.join('\n  ') : ''}`);
}
process.exit(bad ? 1 : 0);
