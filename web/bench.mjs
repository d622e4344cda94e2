// The browser build's load time and speed, in real time, in headless
// Chromium (Debian's, software WebGL), on web/dist/ served from localhost.
// A fresh browser per case; each figure is the median of --runs runs.
//
//   npm install --prefix /tmp/pw playwright-core@1.66.1   (from npm, no browser download)
//   python3 -m http.server -d web/dist 8765 &
//   NODE_PATH=/tmp/pw/node_modules node web/bench.mjs [--url http://127.0.0.1:8765] [--runs 3]
//
// Prints a Markdown table: first frame (ms after navigation started),
// steps per second, and frames per second of each case.
import { launch, status, stopped } from "./page.mjs";

const arg = (name, dflt) => {
  const i = process.argv.indexOf(name);
  return i > 0 ? process.argv[i + 1] : dflt;
};
const url = arg("--url", "http://127.0.0.1:8765");
const runs = Number(arg("--runs", "3"));
const CASES = [
  ["20 agents, 1 step a frame", "preset=2&seed=1&run_to=600"],
  ["20 agents, fastest", "preset=2&seed=1&run_to=3000&fastest=1"],
  ["1 000 agents (5×10 tiles), 1 step a frame", "preset=2&seed=1&agents=1000&field.tiles=[5,10]&run_to=300"],
  ["1 000 agents (5×10 tiles), fastest", "preset=2&seed=1&agents=1000&field.tiles=[5,10]&run_to=600&fastest=1"],
];

async function once(query) {
  const browser = await launch();
  try {
    const page = await browser.newPage({ viewport: { width: 1400, height: 900 } });
    await page.goto(`${url}/index.html?${query}`);
    await stopped(page, true);
    return await status(page);
  } finally {
    await browser.close();
  }
}

const median = (xs) => xs.slice().sort((a, b) => a - b)[Math.floor(xs.length / 2)];
console.log("| case | first frame, ms | steps/s | frames/s |");
console.log("|---|---|---|---|");
for (const [name, query] of CASES) {
  const got = [];
  for (let i = 0; i < runs; i++) {
    const s = await once(query);
    if (s.error) throw new Error(`${name}: ${s.error}`);
    got.push(s);
  }
  const col = (k) => median(got.map((s) => Number(s[k])));
  const span = (k) => `${Math.min(...got.map((s) => Number(s[k])))}–${Math.max(...got.map((s) => Number(s[k])))}`;
  console.log(`| ${name} | ${col("firstFrameMs")} (${span("firstFrameMs")}) | ${col("stepsPerS")} (${span("stepsPerS")}) | ${col("fps")} |`);
}
