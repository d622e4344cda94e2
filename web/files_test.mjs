// The page's files, clicked as a user would (playwright-core driving
// Debian's Chromium): "time series CSV" and "summary.json" under Export
// must download, and "Load state" must open the browser's file picker and
// go on from the checkpoint given. web/test_web.py runs this and compares
// what it saved with `marsim run`'s files.
//
//   node web/files_test.mjs URL OUT_DIR CHECKPOINT      (NODE_PATH finds playwright-core)
//
// The buttons are found where egui lays them out in a 1400 × 900 viewport
// with the side panel scrolled to its end (the default fonts are built in,
// so the layout is the same on every machine).
import { writeFileSync } from "node:fs";

import { launch, status, stopped } from "./page.mjs";

const [url, out, checkpoint] = process.argv.slice(2);
const BUTTONS = { timeseries: [1179, 867], summary: [1272, 867], loadState: [490, 10] };

// A fresh browser and page at `url`, run until the page stops; `act` gets the page.
async function inPage(act, options = {}) {
  const browser = await launch();
  try {
    const page = await browser.newPage({ viewport: { width: 1400, height: 900 }, ...options });
    // Listening from the start turns Playwright's file-chooser interception
    // on before any click (attached at the click, it raced the picker).
    const chooser = new Promise((resolve) => page.once("filechooser", resolve));
    page.chooser = () => Promise.race([
      chooser,
      new Promise((_, reject) => setTimeout(() => reject(new Error("no file picker opened")), 30000)),
    ]);
    await page.goto(url);
    await stopped(page);
    return await act(page);
  } finally {
    await browser.close();
  }
}

const [ran, saved] = await inPage(async (page) => {
  const ran = await status(page);
  const saved = {};
  for (const key of ["timeseries", "summary"]) {
    // To the side panel's end (a download scrolls it back to the top).
    await page.mouse.move(1180, 600);
    for (let i = 0; i < 30; i++) {
      await page.mouse.wheel(0, 400);
      await page.waitForTimeout(50);
    }
    await page.waitForTimeout(1500);
    const [download] = await Promise.all([
      page.waitForEvent("download", { timeout: 30000 }),
      page.mouse.click(...BUTTONS[key]),
    ]);
    const name = download.suggestedFilename();
    await download.saveAs(`${out}/${name}`);
    saved[key] = name;
  }
  return [ran, saved];
}, { acceptDownloads: true });
// Load state in a page of its own, fresh.
const loaded = await inPage(async (page) => {
  const [chooser] = await Promise.all([page.chooser(), page.mouse.click(...BUTTONS.loadState)]);
  await chooser.setFiles(checkpoint);
  await page.waitForFunction((ran) => document.getElementById("marsim-status")?.dataset.step !== ran,
    ran.step, { timeout: 30000 });
  return await status(page);
});
writeFileSync(`${out}/result.json`, JSON.stringify({ ran, saved, loaded }));
