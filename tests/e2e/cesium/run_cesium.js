// Opens a 3D Tiles tileset in CesiumJS in headless Chromium and prints one line "RESULT <json>":
// the tileset centre (cartographic), the deepest tile and triangles drawn in a far and a near view, the
// tiles that failed, the model's pixel count; writes a screenshot. Used by tests/e2e/test_cesium.cpp.
//
//   node run_cesium.js --npm <dir with node_modules/{cesium,playwright-core}> --chromium <executable>
//                      --tileset <folder with tileset.json> --shot <png> [--width 960 --height 600]
//                      [--view near|far (what the screenshot shows; near: one building close up)]
//
// Everything is served by a loopback HTTP server started here; every request that is not for it is
// aborted (and counted), so the test never touches the network.
"use strict";
const http = require("http");
const fs = require("fs");
const path = require("path");

function args() {
  const a = { width: 960, height: 600, view: "near" };
  for (let i = 2; i + 1 < process.argv.length; i += 2) a[process.argv[i].replace(/^--/, "")] = process.argv[i + 1];
  for (const k of ["npm", "chromium", "tileset", "shot"]) if (!a[k]) throw new Error("missing --" + k);
  return a;
}

const types = { ".html": "text/html", ".js": "text/javascript", ".css": "text/css", ".json": "application/json",
                ".glb": "model/gltf-binary", ".png": "image/png", ".jpg": "image/jpeg", ".wasm": "application/wasm",
                ".b3dm": "application/octet-stream", ".svg": "image/svg+xml" };

function serve(roots) {
  const server = http.createServer((req, res) => {
    const url = decodeURIComponent(new URL(req.url, "http://x").pathname);
    let file = null;
    for (const [prefix, dir] of roots) {
      if (url === prefix || url.startsWith(prefix.endsWith("/") ? prefix : prefix + "/")) {
        const rel = prefix.endsWith("/") ? url.slice(prefix.length) : url.slice(prefix.length + 1);
        const f = path.resolve(dir, rel);
        if (f.startsWith(path.resolve(dir))) file = f;
        break;
      }
    }
    if (!file || !fs.existsSync(file) || fs.statSync(file).isDirectory()) {
      res.writeHead(404);
      return res.end();
    }
    res.writeHead(200, { "Content-Type": types[path.extname(file)] || "application/octet-stream" });
    fs.createReadStream(file).pipe(res);
  });
  return new Promise((resolve) => server.listen(0, "127.0.0.1", () => resolve(server)));
}

(async () => {
  const a = args();
  const { chromium } = require(path.join(a.npm, "node_modules", "playwright-core"));
  const server = await serve([
    ["/cesium", path.join(a.npm, "node_modules", "cesium", "Build", "Cesium")],
    ["/tileset", a.tileset],
    ["/", __dirname],  // index.html
  ]);
  const base = "http://127.0.0.1:" + server.address().port;
  const browser = await chromium.launch({
    executablePath: a.chromium,
    headless: true,
    args: ["--no-sandbox", "--disable-background-networking", "--disable-component-update", "--disable-sync",
           "--no-first-run", "--enable-unsafe-swiftshader", "--use-angle=swiftshader"],
  });
  let blocked = 0;
  const consoleErrors = [];
  try {
    const context = await browser.newContext({ viewport: { width: +a.width, height: +a.height } });
    const tab = await context.newPage();
    await tab.route("**/*", (route) => {
      if (route.request().url().startsWith(base + "/")) return route.continue();
      ++blocked;
      return route.abort();
    });
    tab.on("console", (m) => { if (m.type() === "error") consoleErrors.push(m.text()); });
    tab.on("pageerror", (e) => consoleErrors.push(String(e)));
    await tab.goto(base + "/index.html");
    await tab.waitForFunction(() => window.citylodReady === true, null, { timeout: 60000 });
    const webgl2 = await tab.evaluate(() => !!document.createElement("canvas").getContext("webgl2"));
    const result = await tab.evaluate(([u, v]) => window.runCitylodTest(u, v), ["/tileset/tileset.json", a.view]);
    await tab.screenshot({ path: a.shot });
    result.webgl2 = webgl2;
    result.blockedRequests = blocked;
    result.consoleErrors = consoleErrors;
    process.stdout.write("RESULT " + JSON.stringify(result) + "\n");
  } finally {
    await browser.close();
    server.close();
  }
})().catch((e) => {
  process.stderr.write("run_cesium.js: " + (e && e.stack ? e.stack : e) + "\n");
  process.exit(1);
});
