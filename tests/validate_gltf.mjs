// The Khronos glTF validator on one file: prints its report's issue counts and messages as JSON.
// usage: node validate_gltf.mjs VALIDATOR_DIR FILE
import fs from "fs";
import path from "path";
import { pathToFileURL } from "url";

const [dir, file] = process.argv.slice(2);
const validator = (await import(pathToFileURL(path.join(dir, "index.js")).href)).default;
const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)), {
  maxIssues: 100,
  externalResourceFunction: () => Promise.reject(new Error("no external resources")),
});
const { numErrors, numWarnings, numInfos, messages } = report.issues;
console.log(JSON.stringify({ numErrors, numWarnings, numInfos, messages }));
