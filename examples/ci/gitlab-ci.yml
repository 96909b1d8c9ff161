# .gitlab-ci.yml: the stability suite in every pipeline; GitLab reads the JUnit report
# (artifacts:reports:junit) into the merge request's test summary.
stability:
  image: python:3.11
  stage: test
  timeout: 1h
  variables:
    PIP_CACHE_DIR: "$CI_PROJECT_DIR/.cache/pip"
    XDG_CACHE_HOME: "$CI_PROJECT_DIR/.cache"
  cache:
    key: humanoid-walk
    paths:
      - .cache/pip
      - .cache/humanoid-walk
  script:
    - pip install -e .
    - humanoid-walk check examples/ci/stability.toml --junit reports/stability.xml --workers 2
  artifacts:
    when: always
    paths:
      - reports/stability.xml
    reports:
      junit: reports/stability.xml
