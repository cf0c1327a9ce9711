// Bundle the browser modules of js/ with esbuild into sfwidgets/static/ (what the widgets load
// and the wheel ships). Every module with a default export (an anywidget front end) and
// standalone.js (the offline page renderer) is an entry; each bundle is one ES module with its
// imports inlined, since anywidget loads a widget's _esm from a single blob URL. Only relative
// imports of js/ files are allowed: a bare or URL import (a CDN) fails the build.
// build.json records the sha256 of every js/ file the bundles came from, so that the Python
// side (sfwidgets/widgets/_assets.py) can tell a stale bundle from a fresh one.
//
//   node scripts/build_js.mjs            # build into sfwidgets/static
//   node scripts/build_js.mjs --out DIR  # build somewhere else (tests/test_wheel.py compares)
//   node scripts/build_js.mjs --src DIR  # other sources (tests of the build's own rules)
//   node scripts/build_js.mjs --page FILE  # only the documentation pages' script (see below)
import { createHash } from "node:crypto";
import { copyFileSync, mkdirSync, readdirSync, readFileSync, renameSync, rmSync, writeFileSync } from "node:fs";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath } from "node:url";
import * as esbuild from "esbuild";

const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), "..");
const arg = (name, fallback) => {
  const i = process.argv.indexOf(name);
  return i > 0 ? resolve(process.argv[i + 1]) : fallback;
};
const SRC = arg("--src", join(ROOT, "js"));
const OUT = arg("--out", join(ROOT, "sfwidgets", "static"));

const sources = readdirSync(SRC)
  .filter((f) => f.endsWith(".js") || f.endsWith(".css"))
  .sort();
const entries = sources.filter(
  (f) => f === "standalone.js" || (f.endsWith(".js") && /^export default\b/m.test(readFileSync(join(SRC, f), "utf8"))),
);

// Refuse every import that is not a js/ file: no CDN, no npm package in the browser bundle.
const localOnly = {
  name: "local-only",
  setup(build) {
    build.onResolve({ filter: /.*/ }, (args) => {
      if (args.kind === "entry-point") return undefined;
      if (!/^\.\/[\w.-]+\.js$/.test(args.path)) {
        return {
          errors: [{ text: `only imports of "./file.js" in js/ are allowed, found ${JSON.stringify(args.path)}` }],
        };
      }
      return undefined;
    });
  },
};

// --page FILE: standalone.js's renderPage, run when the page has loaded, bundled as one classic
// script (an IIFE) for the documentation's notebook pages (tools/make_docs_pages.py): Chromium
// refuses module scripts on file:// pages and runs classic ones. Not part of the widgets' bundle.
const PAGE = arg("--page", null);
if (PAGE) {
  const runner =
    'import { renderPage } from "./standalone.js";\n' +
    'document.addEventListener("DOMContentLoaded", () => {\n' +
    "  renderPage().catch((err) => {\n" +
    "    document.documentElement.dataset.sfwError = String(err);\n" +
    "    console.error(err);\n" +
    "  });\n" +
    "});\n";
  try {
    await esbuild.build({
      absWorkingDir: ROOT,
      stdin: { contents: runner, resolveDir: SRC, sourcefile: "docs-page.js", loader: "js" },
      outfile: PAGE,
      bundle: true,
      format: "iife",
      target: "es2020",
      charset: "utf8",
      legalComments: "none",
      logLevel: "warning",
      banner: { js: "// js/standalone.js, run on a documentation page (scripts/build_js.mjs --page)" },
      plugins: [localOnly],
    });
  } catch (err) {
    console.error(err.message || err);
    process.exit(1);
  }
  console.log(`built the documentation page script ${PAGE}`);
  process.exit(0);
}

const tmp = `${OUT}.tmp-${process.pid}`;
rmSync(tmp, { recursive: true, force: true });
mkdirSync(tmp, { recursive: true });
try {
  await esbuild.build({
    absWorkingDir: ROOT, // the bundles name their parts "js/x.js" wherever the build runs from
    entryPoints: entries.map((f) => join(SRC, f)),
    outdir: tmp,
    bundle: true,
    format: "esm",
    target: "es2020",
    charset: "utf8",
    legalComments: "none",
    logLevel: "warning",
    plugins: [localOnly],
  });
  for (const f of sources.filter((s) => s.endsWith(".css"))) copyFileSync(join(SRC, f), join(tmp, f));
  const sha = (f) =>
    createHash("sha256")
      .update(readFileSync(join(SRC, f)))
      .digest("hex");
  const manifest = { esbuild: esbuild.version, entries, sources: Object.fromEntries(sources.map((f) => [f, sha(f)])) };
  writeFileSync(join(tmp, "build.json"), `${JSON.stringify(manifest, null, 1)}\n`);
  rmSync(OUT, { recursive: true, force: true });
  mkdirSync(dirname(OUT), { recursive: true });
  renameSync(tmp, OUT);
} catch (err) {
  rmSync(tmp, { recursive: true, force: true });
  console.error(err.message || err);
  process.exit(1);
}
console.log(`built ${entries.length} bundles into ${OUT}`);
