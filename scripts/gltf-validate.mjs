// Runs the Khronos glTF validator (npm package gltf-validator, which scripts/setup.sh
// installs into .tools/) on each file given and prints one summary line a file, then
// each message. Exit 0 when no file has an error or a warning, 1 otherwise, 3 when the
// validator is not installed.
import { createRequire } from "node:module";
import { readFileSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";

const root = join(dirname(fileURLToPath(import.meta.url)), "..");
const modules = process.env.FRANKENLAB_NODE_MODULES ?? join(root, ".tools", "node_modules");
let validator;
try {
  validator = createRequire(join(modules, "noop.js"))("gltf-validator");
} catch (e) {
  console.error(`gltf-validate: gltf-validator is not installed in ${modules} (bash scripts/setup.sh installs it)`);
  process.exit(3);
}

let failed = false;
for (const file of process.argv.slice(2)) {
  const report = await validator.validateBytes(new Uint8Array(readFileSync(file)), { maxIssues: 100 });
  const i = report.issues;
  console.log(`${file}: ${i.numErrors} errors, ${i.numWarnings} warnings, ${i.numInfos} infos, ${i.numHints} hints (validator ${report.validatorVersion})`);
  for (const m of i.messages) {
    console.log(`  ${["error", "warning", "info", "hint"][m.severity]} ${m.code} ${m.pointer ?? ""}: ${m.message}`);
  }
  failed ||= i.numErrors > 0 || i.numWarnings > 0;
}
process.exit(failed ? 1 : 0);
