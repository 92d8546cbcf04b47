"""ament_python package hand_grasp: model, simulator, nodes and tools of the three-finger hand."""
from glob import glob

from setuptools import find_packages, setup

PACKAGE = 'hand_grasp'

# Executables installed to lib/hand_grasp/, where `ros2 run hand_grasp EXE` looks.
# Each entry does real work; see README.md for the table.
CONSOLE_SCRIPTS = [
    'stability_map = hand_grasp.cli.stability_map:main',
    'design_sweep = hand_grasp.cli.design_sweep:main',
    'design_study = hand_grasp.cli.design_study:main',
    'stability_monitor = hand_grasp.nodes.stability_monitor:main',
    'hand_sim = hand_grasp.nodes.hand_sim:main',
    'bag_recorder = hand_grasp.nodes.bag_recorder:main',
    'bag_player = hand_grasp.nodes.bag_player:main',
    'scenario_table = hand_grasp.cli.scenario_table:main',
    'grasp_figure = hand_grasp.cli.grasp_figure:main',
    'physics_check = hand_grasp.cli.physics_check:main',
    'hand_description = hand_grasp.cli.hand_description:main',
]

setup(
    name=PACKAGE,
    version='0.1.0',
    packages=find_packages(include=[PACKAGE, f'{PACKAGE}.*']),
    data_files=[
        ('share/ament_index/resource_index/packages', [f'resource/{PACKAGE}']),
        (f'share/{PACKAGE}', ['package.xml']),
        (f'share/{PACKAGE}/config', glob('config/*.yaml')),
        (f'share/{PACKAGE}/config/scenarios', glob('config/scenarios/*.yaml')),
        (f'share/{PACKAGE}/config/scenarios/lift', glob('config/scenarios/lift/*.yaml')),
        (f'share/{PACKAGE}/config/parts', glob('config/parts/*.yaml')),
        (f'share/{PACKAGE}/launch', glob('launch/*.launch.py')),
        (f'share/{PACKAGE}/urdf', glob('urdf/*.urdf')),          # the Table's (hand_description --out)
    ],
    install_requires=['setuptools'],
    zip_safe=False,
    maintainer='hand_grasp developers',
    maintainer_email='hand-grasp@example.com',
    description='Simulator and grasp-stability monitor of a three-finger under-actuated hand.',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={'console_scripts': CONSOLE_SCRIPTS},
)
