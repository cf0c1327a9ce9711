"""The widgets also work in Notebook 7 (served by the same Jupyter server at /notebooks/)."""

from __future__ import annotations


def test_carousel_and_canvas_in_notebook7(lab, setup_code):
    lab.server.write_notebook(
        "nb7.ipynb",
        [
            setup_code("hands", answers=40),
            "fam.build()\nfrom sfwidgets.widgets import ClassifyCarousel, TugCanvas\n"
            "c = ClassifyCarousel(fam, cards=3)\nc",
            "t = TugCanvas(fam)\nt",
        ],
    )
    page = lab.page
    lab.open("nb7.ipynb", app="notebook")
    # run all through the menu, as a user would in Notebook 7 (tests/browser/README.md)
    page.get_by_role("menuitem", name="Run", exact=True).click()
    page.locator("li.lm-Menu-item[data-command='runmenu:run-all']").click()
    lab.wait_idle()
    lab.assert_no_cell_errors()
    carousel = lab.widget("sfw-carousel")
    canvas = lab.widget("sfw-tug")
    before = lab.kernel.value("len(fam.answers)")
    qid = int(carousel.locator("[data-testid='sfw-big-card']").get_attribute("data-qid"))
    carousel.get_by_role("button", name="Legal", exact=True).click()
    page.wait_for_function(
        "(n) => document.querySelector(\"[data-testid='sfw-carousel']\").dataset.answered === String(n)",
        arg=before + 1,
        polling="raf",
        timeout=30_000,
    )
    assert lab.kernel.value("fam.answers[-1]") == [qid, True]
    assert canvas.locator("path").count() >= 1
