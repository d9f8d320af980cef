// Validates a .glb with the Khronos glTF validator; prints a JSON summary on stdout.
// Usage: node validate.mjs FILE.glb
import { validateBytes } from 'gltf-validator';
import { readFileSync } from 'fs';

const file = process.argv[2];
const report = await validateBytes(new Uint8Array(readFileSync(file)), { maxIssues: 100 });
console.log(JSON.stringify({
  errors: report.issues.numErrors,
  warnings: report.issues.numWarnings,
  messages: report.issues.messages.filter((m) => m.severity <= 1)
                .map((m) => `${m.code} ${m.pointer ?? ''} ${m.message}`),
}));
