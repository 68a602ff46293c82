"""The page in headless Chromium: draw a wall, run A*, read the table; compare; screenshot.

Debian's Chromium, driven by Playwright (`.ci/run` installs it; a browser that cannot
start fails these tests in CI). Screenshots go to ``test-artifacts/``.
"""

from __future__ import annotations

import math
from pathlib import Path

import httpx2 as httpx

ARTIFACTS = Path(__file__).resolve().parents[2] / "test-artifacts"


def open_page(browser, url):
    page = browser.new_page(viewport={"width": 1400, "height": 950})
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(url + "/")
    page.wait_for_selector("body[data-ready='1']", timeout=30000)
    return page, errors


def draw_wall(page, column, rows):
    box = page.locator("#grid").bounding_box()
    size = page.evaluate("window.navlab.painter.size")
    page.mouse.move(box["x"] + (column + 0.5) * size, box["y"] + (rows[0] + 0.5) * size)
    page.mouse.down()
    for r in rows:
        page.mouse.move(box["x"] + (column + 0.5) * size, box["y"] + (r + 0.5) * size)
    page.mouse.up()


def test_draw_a_wall_run_astar_and_read_the_table(browser, server_url):
    page, errors = open_page(browser, server_url)
    draw_wall(page, 20, range(0, 21))
    grid = page.evaluate("window.navlab.grid.rows()")
    assert all(grid[r][20] == "#" for r in range(21)) and grid[21][20] == "."
    page.select_option("#algorithm", "astar")
    page.click("#run")
    row = page.wait_for_selector("#results tbody tr[data-algorithm='astar']")
    page.click("#finish")
    cost_text = row.query_selector("td.cost").get_attribute("data-value")
    status = row.query_selector("td.status").inner_text()
    assert status == "found"
    path = page.evaluate("window.navlab.lastResult.path")
    # the drawn path goes round the wall, through free cells only
    assert all(grid[y][x] == "." for x, y in path)
    assert any(y >= 21 for x, y in path if x == 20)
    # the table shows what the API answers for the same problem
    start = page.evaluate("window.navlab.grid.start")
    goal = page.evaluate("window.navlab.grid.goal")
    api = httpx.post(server_url + "/api/plan", json={"grid": grid, "start": start,
                                                     "goal": goal, "algorithm": "astar"},
                     timeout=60).json()
    assert math.isclose(float(cost_text), api["cost"], rel_tol=1e-12)
    assert api["path"] == path
    ARTIFACTS.mkdir(exist_ok=True)
    page.screenshot(path=str(ARTIFACTS / "playground-astar.png"))
    assert errors == []
    page.close()


def test_compare_planners_side_by_side(browser, server_url):
    page, errors = open_page(browser, server_url)
    draw_wall(page, 15, range(4, 25))
    page.click("#compare")
    page.wait_for_selector("#panels .panel")
    names = page.eval_on_selector_all("#results tbody tr", "rs => rs.map(r => r.dataset.algorithm)")
    assert {"bfs", "dijkstra", "astar", "jps"} <= set(names)
    costs = {n: float(page.get_attribute(f"#results tr[data-algorithm='{n}'] td.cost",
                                         "data-value")) for n in ("dijkstra", "astar", "jps")}
    assert math.isclose(costs["dijkstra"], costs["astar"]) and math.isclose(costs["astar"],
                                                                          costs["jps"])
    assert len(page.query_selector_all("#panels .panel canvas")) == len(names)
    ARTIFACTS.mkdir(exist_ok=True)
    page.screenshot(path=str(ARTIFACTS / "playground-compare.png"), full_page=True)
    assert (ARTIFACTS / "playground-compare.png").stat().st_size > 10_000
    assert errors == []
    page.close()


def test_load_a_built_in_map_and_a_bad_request_is_shown(browser, server_url):
    page, errors = open_page(browser, server_url)
    page.select_option("#map-select", "arena")
    page.wait_for_function("window.navlab.grid.width === 49")
    page.click("#run")
    page.wait_for_selector("#results tbody tr[data-algorithm='astar']")
    assert page.inner_text("#message").startswith("astar: found")
    # a robot plan with a zero cell size: the API refuses it and the page says which field
    page.fill("#radius", "0.3")
    page.fill("#resolution", "0")
    page.click("#run")
    page.wait_for_selector("#message.error")
    assert "resolution" in page.inner_text("#message")
    assert errors == []
    page.close()


def test_drive_the_robot_and_draw_a_wall_in_its_way(browser, server_url):
    page, errors = open_page(browser, server_url)
    page.evaluate("() => { const g = window.navlab.grid; g.start = [3, 12]; g.goal = [36, 12]; }")
    page.fill("#radius", "0.15")
    page.select_option("#controller", "dwa")
    page.select_option("#drive-planner", "astar")
    page.click("#drive-start")
    page.wait_for_function("window.navlab.drive && window.navlab.drive.trail.length > 0")
    draw_wall(page, 20, range(6, 19))    # an obstacle the robot's map does not show
    page.wait_for_function("window.navlab.drive && window.navlab.drive.known.size > 0",
                           timeout=60000)
    ARTIFACTS.mkdir(exist_ok=True)
    page.screenshot(path=str(ARTIFACTS / "playground-drive.png"))
    page.wait_for_function("window.navlab.lastDrive !== null", timeout=120000)
    res = page.evaluate("window.navlab.lastDrive.result")
    assert res["reason"] == "goal reached" and res["collisions"] == 0
    assert "goal reached" in page.inner_text("#drive-status")
    # the robot went round the drawn wall (its track crosses column 20 outside rows 6-18)
    trail = page.evaluate("window.navlab.lastDrive.trail")
    near = [(x, y) for x, y in trail if abs(x - 20) < 0.5]
    assert near and all(y < 6 - 1.4 or y > 18 + 1.4 for _, y in near)
    grid = page.evaluate("window.navlab.grid.rows()")
    assert all(grid[r][20] == "#" for r in range(6, 19))
    assert any(e["kind"] == "replan" for e in res["events"])
    assert errors == []
    page.close()
