// Opens a glTF file in three.js (GLTFLoader, a studio environment, bloom) in headless
// Chromium and saves a screenshot: a check of an export in a real viewer, and the
// pictures in docs/GLTF.md. Needs Debian's chromium and, from the npm registry, three
// and playwright-core in .tools/ (docs/GLTF.md has the commands).
//
//   node scripts/gltf-view/view.mjs FILE.glb OUT.png [WIDTHxHEIGHT] [--bloom S]
//        [--camera EX,EY,EZ:TX,TY,TZ] [--shade]
//
// --bloom is the bloom pass's strength (0 for none); --camera looks from E at T
// (default: the file's first camera, else a view of the whole scene); --shade draws
// every surface grey and lit with its triangles' edges, to show the shapes.
import { createServer } from "node:http";
import { readFileSync, existsSync } from "node:fs";
import { createRequire } from "node:module";
import { dirname, join, extname } from "node:path";
import { fileURLToPath } from "node:url";

const here = dirname(fileURLToPath(import.meta.url));
const modules = process.env.FRANKENLAB_NODE_MODULES ?? join(here, "..", "..", ".tools", "node_modules");
const [file, out, size = "960x640", ...rest] = process.argv.slice(2);
if (!file || !out) {
  console.error("usage: view.mjs FILE.glb OUT.png [WIDTHxHEIGHT] [--bloom S] [--camera EX,EY,EZ:TX,TY,TZ] [--shade]");
  process.exit(2);
}
const option = (name, fallback) => {
  const i = rest.indexOf(name);
  return i >= 0 ? rest[i + 1] : fallback;
};
const [width, height] = size.split("x").map(Number);
const { chromium } = createRequire(join(modules, "noop.js"))("playwright-core");

const types = { ".html": "text/html", ".js": "text/javascript", ".mjs": "text/javascript", ".glb": "model/gltf-binary", ".gltf": "model/gltf+json" };
const server = createServer((req, res) => {
  const url = decodeURIComponent(req.url.split("?")[0]);
  const path = url === "/" ? join(here, "page.html")
    : url === "/model" ? file
    : url.startsWith("/three/") ? join(modules, url)
    : null;
  if (!path || !existsSync(path)) { res.writeHead(404); res.end(); return; }
  res.writeHead(200, { "content-type": types[extname(path)] ?? "application/octet-stream" });
  res.end(readFileSync(path));
});
await new Promise((ok) => server.listen(0, "127.0.0.1", ok));
const port = server.address().port;

const browser = await chromium.launch({
  executablePath: "/usr/bin/chromium",
  args: ["--headless", "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
    "--disable-background-networking", "--disable-component-update", "--disable-sync", "--no-first-run"],
});
const page = await browser.newPage({ viewport: { width, height } });
page.on("console", (m) => console.error(`page: ${m.text()}`));
const query = new URLSearchParams({
  bloom: option("--bloom", "0.9"),
  camera: option("--camera", ""),
  shade: rest.includes("--shade") ? "1" : "0",
});
await page.goto(`http://127.0.0.1:${port}/?${query}`);
const result = await page.waitForFunction(() => window.done, null, { timeout: 120000 }).then((h) => h.jsonValue());
if (result !== true) {
  console.error(`gltf-view: ${result}`);
  await browser.close();
  server.close();
  process.exit(1);
}
await page.screenshot({ path: out });
console.log(out);
await browser.close();
server.close();
