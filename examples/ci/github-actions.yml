# .github/workflows/stability.yml: the stability suite on every push and pull request, its JUnit
# report kept as an artifact and shown as a check (mikepenz/action-junit-report).
name: stability
on:
  push:
  pull_request:
jobs:
  stability:
    runs-on: ubuntu-latest
    timeout-minutes: 60
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
          cache: pip
      - name: Cache the compiled robot models
        uses: actions/cache@v4
        with:
          path: ~/.cache/humanoid-walk
          key: humanoid-walk-models-${{ hashFiles('pyproject.toml', 'models/robots/*.toml') }}
      - name: Install
        run: pip install -e .
      - name: Stability suite
        run: humanoid-walk check examples/ci/stability.toml --junit reports/stability.xml --workers 2
      - name: Keep the report
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: stability-junit
          path: reports/stability.xml
      - name: Show the report
        if: always()
        uses: mikepenz/action-junit-report@v4
        with:
          report_paths: reports/stability.xml
